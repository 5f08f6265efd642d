#include "render/composite/binary_swap.h"

#include <chrono>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "render/raster/fragment_order.h"

namespace voxstore::render {
namespace {

constexpr int kFoldTag = kCompositeTagFirst;
constexpr int kSwapTagFirst = kCompositeTagFirst + 1;  // + round, rounds < 32
constexpr int kGatherTag = kCompositeTagFirst + 40;

// A message: this header, then RGBA (4 floats) and Z (1 float) for pixels [first, last).
struct PieceHeader {
  uint32_t width, height;
  uint64_t first, last;
};
constexpr size_t kBytesPerPixel = 5 * sizeof(float);

// A packed message, in a buffer that is written once (not zeroed first).
struct Packed {
  std::unique_ptr<std::byte[]> data;
  size_t size = 0;
  std::span<const std::byte> bytes() const { return {data.get(), size}; }
};

Packed PackPixels(const Image& image, uint64_t first, uint64_t last) {
  const PieceHeader header{static_cast<uint32_t>(image.width), static_cast<uint32_t>(image.height), first, last};
  const size_t n = last - first;
  Packed packed{std::make_unique_for_overwrite<std::byte[]>(sizeof header + n * kBytesPerPixel),
                sizeof header + n * kBytesPerPixel};
  std::byte* out = packed.data.get();
  std::memcpy(out, &header, sizeof header);
  std::memcpy(out + sizeof header, image.rgba.data() + 4 * first, n * 4 * sizeof(float));
  std::memcpy(out + sizeof header + n * 4 * sizeof(float), image.depth.data() + first, n * sizeof(float));
  return packed;
}

// Checks a piece from rank `from` against this frame and the range it must cover.
Result<PieceHeader> ReadHeader(const std::vector<std::byte>& bytes, const Image& image, int from) {
  PieceHeader h{};
  const std::string who = "composite: rank " + std::to_string(from);
  if (bytes.size() < sizeof h) return Status::Corruption(who + " sent a truncated frame piece");
  std::memcpy(&h, bytes.data(), sizeof h);
  if (h.width != static_cast<uint32_t>(image.width) || h.height != static_cast<uint32_t>(image.height)) {
    return Status::InvalidArgument(who + " sent a " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                                   " frame, expected " + std::to_string(image.width) + "x" +
                                   std::to_string(image.height));
  }
  const uint64_t pixels = static_cast<uint64_t>(image.width) * image.height;
  if (h.first > h.last || h.last > pixels || bytes.size() != sizeof h + (h.last - h.first) * kBytesPerPixel) {
    return Status::Corruption(who + " sent a malformed frame piece");
  }
  return h;
}

// Merges a piece that must cover pixels [first, last) into `image`: each pixel keeps the closer
// fragment.
Status MergePiece(const std::vector<std::byte>& bytes, Image* image, int from, uint64_t first, uint64_t last) {
  VOXSTORE_ASSIGN_OR_RETURN(const PieceHeader h, ReadHeader(bytes, *image, from));
  if (h.first != first || h.last != last) {
    return Status::Corruption("composite: rank " + std::to_string(from) + " sent pixels " + std::to_string(h.first) +
                              ".." + std::to_string(h.last) + ", expected " + std::to_string(first) + ".." +
                              std::to_string(last));
  }
  const size_t n = last - first;
  const std::byte* rgba_in = bytes.data() + sizeof h;
  const std::byte* depth_in = rgba_in + 4 * n * sizeof(float);
  for (size_t k = 0; k < n; ++k) {
    float depth, rgba[4];
    std::memcpy(&depth, depth_in + k * sizeof(float), sizeof depth);
    const size_t p = first + k;
    if (depth > image->depth[p]) continue;  // farther: cannot win
    std::memcpy(rgba, rgba_in + 4 * k * sizeof(float), sizeof rgba);
    if (FragmentCloser(depth, rgba, image->depth[p], &image->rgba[4 * p])) {
      image->depth[p] = depth;
      std::memcpy(&image->rgba[4 * p], rgba, sizeof rgba);
    }
  }
  return Status::Ok();
}

// Copies a gathered piece into the final frame (rank 0); empty pieces come from folded ranks.
Status PlacePiece(const std::vector<std::byte>& bytes, Image* image, int from) {
  if (bytes.empty()) return Status::Ok();
  VOXSTORE_ASSIGN_OR_RETURN(const PieceHeader h, ReadHeader(bytes, *image, from));
  const size_t n = h.last - h.first;
  std::memcpy(image->rgba.data() + 4 * h.first, bytes.data() + sizeof h, 4 * n * sizeof(float));
  std::memcpy(image->depth.data() + h.first, bytes.data() + sizeof h + 4 * n * sizeof(float), n * sizeof(float));
  return Status::Ok();
}

class Compositor {
 public:
  Compositor(Communicator& comm, CompositeStats* stats) : comm_(comm), stats_(stats) {}

  Result<Image> Run(Image frame) {
    const int rank = comm_.rank(), size = comm_.size();
    int swappers = 1;
    while (swappers * 2 <= size) swappers *= 2;
    uint64_t first = 0, last = static_cast<uint64_t>(frame.width) * frame.height;
    Packed mine;
    if (rank >= swappers) {
      stats_->folded = true;
      VOXSTORE_RETURN_IF_ERROR(Send(rank - swappers, kFoldTag, PackPixels(frame, first, last)));
    } else {
      if (rank + swappers < size) {
        VOXSTORE_ASSIGN_OR_RETURN(auto bytes, comm_.Receive(rank + swappers, kFoldTag));
        VOXSTORE_RETURN_IF_ERROR(MergePiece(bytes, &frame, rank + swappers, first, last));
      }
      for (int round = 0; (1 << round) < swappers; ++round) {
        const int bit = 1 << round, partner = rank ^ bit;
        const uint64_t mid = first + (last - first) / 2;
        const bool keep_low = (rank & bit) == 0;
        const uint64_t give_first = keep_low ? mid : first, give_last = keep_low ? last : mid;
        VOXSTORE_RETURN_IF_ERROR(Send(partner, kSwapTagFirst + round, PackPixels(frame, give_first, give_last)));
        first = keep_low ? first : mid;
        last = keep_low ? mid : last;
        VOXSTORE_ASSIGN_OR_RETURN(auto bytes, comm_.Receive(partner, kSwapTagFirst + round));
        VOXSTORE_RETURN_IF_ERROR(MergePiece(bytes, &frame, partner, first, last));
        ++stats_->swap_rounds;
      }
      // Rank 0's piece is in its frame already.
      if (rank != 0) mine = PackPixels(frame, first, last);
    }
    if (rank != 0) {
      stats_->bytes_sent += mine.size;
      VOXSTORE_RETURN_IF_ERROR(GatherToRoot(comm_, kGatherTag, mine.bytes()).status());
      return Image();
    }
    VOXSTORE_ASSIGN_OR_RETURN(auto pieces, GatherToRoot(comm_, kGatherTag, mine.bytes()));
    for (int from = 1; from < size; ++from) VOXSTORE_RETURN_IF_ERROR(PlacePiece(pieces[from], &frame, from));
    return frame;
  }

 private:
  Status Send(int to, int tag, const Packed& packed) {
    stats_->bytes_sent += packed.size;
    return comm_.Send(to, tag, packed.bytes());
  }

  Communicator& comm_;
  CompositeStats* stats_;
};

}  // namespace

Result<Image> CompositeFrames(Communicator& comm, Image frame, CompositeStats* stats) {
  CompositeStats local;
  CompositeStats* s = stats ? stats : &local;
  *s = CompositeStats{};
  const auto start = std::chrono::steady_clock::now();
  Result<Image> result = Compositor(comm, s).Run(std::move(frame));
  s->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace voxstore::render
