// Collectives over Communicator's point-to-point messages. Rank 0 is the root of every collective;
// the linear fan-in/fan-out is plenty for the rank counts of a cluster query (one message per rank).
#include "storage/base/communicator.h"

#include <cstring>
#include <optional>
#include <string>

namespace voxstore {
namespace {

// A Status as bytes: one byte of code, then the message.
std::vector<std::byte> EncodeStatus(const Status& status) {
  std::vector<std::byte> bytes(1 + status.message().size());
  bytes[0] = static_cast<std::byte>(status.code());
  std::memcpy(bytes.data() + 1, status.message().data(), status.message().size());
  return bytes;
}

Status MalformedStatus(int from) {
  return Status::Corruption("rank " + std::to_string(from) + ": malformed status message");
}

// The Status EncodeStatus wrote, or nothing when the bytes are not one.
std::optional<Status> DecodeStatus(const std::vector<std::byte>& bytes) {
  if (bytes.empty() || static_cast<int>(bytes[0]) > static_cast<int>(Status::Code::kCancelled)) return std::nullopt;
  std::string message(reinterpret_cast<const char*>(bytes.data()) + 1, bytes.size() - 1);
  switch (static_cast<Status::Code>(bytes[0])) {
    case Status::Code::kOk: return Status::Ok();
    case Status::Code::kInvalidArgument: return Status::InvalidArgument(std::move(message));
    case Status::Code::kNotFound: return Status::NotFound(std::move(message));
    case Status::Code::kCorruption: return Status::Corruption(std::move(message));
    case Status::Code::kIOError: return Status::IOError(std::move(message));
    case Status::Code::kUnsupported: return Status::Unsupported(std::move(message));
    case Status::Code::kCancelled: return Status::Cancelled(std::move(message));
  }
  return std::nullopt;
}

// `status` with its message starting "rank r: " — unless it already does (communicator errors
// name the rank that saw them).
Status NamedByRank(const Status& status, int rank) {
  const std::string prefix = "rank " + std::to_string(rank) + ": ";
  return status.message().starts_with(prefix) ? status : status.WithContext(prefix.substr(0, prefix.size() - 2));
}

}  // namespace

std::string DescribeTimeout(std::chrono::milliseconds timeout) {
  const auto ms = timeout.count();
  return ms % 1000 == 0 ? std::to_string(ms / 1000) + " s" : std::to_string(ms) + " ms";
}

Result<std::vector<std::vector<std::byte>>> GatherToRoot(Communicator& comm, int tag,
                                                         std::span<const std::byte> mine) {
  std::vector<std::vector<std::byte>> gathered;
  if (comm.rank() != 0) {
    VOXSTORE_RETURN_IF_ERROR(comm.Send(0, tag, mine));
    return gathered;
  }
  gathered.emplace_back(mine.begin(), mine.end());
  for (int from = 1; from < comm.size(); ++from) {
    VOXSTORE_ASSIGN_OR_RETURN(auto bytes, comm.Receive(from, tag));
    gathered.push_back(std::move(bytes));
  }
  return gathered;
}

Result<std::vector<std::byte>> BroadcastFromRoot(Communicator& comm, int tag,
                                                 std::span<const std::byte> bytes_at_root) {
  if (comm.rank() != 0) return comm.Receive(0, tag);
  for (int to = 1; to < comm.size(); ++to) VOXSTORE_RETURN_IF_ERROR(comm.Send(to, tag, bytes_at_root));
  return std::vector<std::byte>(bytes_at_root.begin(), bytes_at_root.end());
}

Status AgreeOnStatus(Communicator& comm, int tag, const Status& mine) {
  if (comm.rank() != 0) {
    if (Status sent = comm.Send(0, tag, EncodeStatus(mine)); !sent.ok()) return sent;
    auto agreed = comm.Receive(0, tag);
    if (!agreed.ok()) return agreed.status();
    return DecodeStatus(*agreed).value_or(MalformedStatus(0));
  }
  // One rank agrees with itself: its error is the run's, and naming the rank would only add noise.
  if (comm.size() == 1) return mine;
  // The root decides: its own failure first, then the lowest failing (or unreachable) rank.
  Status agreed = mine.ok() ? Status::Ok() : NamedByRank(mine, 0);
  for (int from = 1; from < comm.size(); ++from) {
    auto bytes = comm.Receive(from, tag);
    Status theirs = bytes.status();
    if (bytes.ok()) {
      const std::optional<Status> decoded = DecodeStatus(*bytes);
      theirs = decoded ? NamedByRank(*decoded, from) : MalformedStatus(from);
    }
    if (agreed.ok() && !theirs.ok()) agreed = theirs;
  }
  // The verdict carries its "rank r: " prefix already, so every rank returns the same message.
  const std::vector<std::byte> verdict = EncodeStatus(agreed);
  for (int to = 1; to < comm.size(); ++to) {
    if (Status sent = comm.Send(to, tag, verdict); !sent.ok() && agreed.ok()) agreed = sent;
  }
  return agreed;
}

}  // namespace voxstore
