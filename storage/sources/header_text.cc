#include "storage/sources/header_text.h"

#include <charconv>

namespace voxstore {
namespace {

constexpr size_t kReadChunk = 4096;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// Splits on whitespace.
std::vector<std::string_view> Tokens(std::string_view text) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsSpace(text[i])) ++i;
    const size_t start = i;
    while (i < text.size() && !IsSpace(text[i])) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

}  // namespace

Result<bool> HeaderLineReader::Next(std::string* line) {
  size_t newline;
  while ((newline = buffer_.find('\n')) == std::string::npos) {
    const uint64_t read_at = offset_ + buffer_.size();
    if (read_at >= file_->Size()) break;
    if (read_at >= kMaxHeaderBytes) {
      return Status::Corruption(file_->path() + ": header is longer than " + std::to_string(kMaxHeaderBytes) +
                                " bytes (no end of header found)");
    }
    char chunk[kReadChunk];
    VOXSTORE_ASSIGN_OR_RETURN(size_t got, file_->ReadAt(read_at, chunk, sizeof chunk));
    if (got == 0) break;
    buffer_.append(chunk, got);
  }
  if (buffer_.empty()) return false;
  const size_t consumed = newline == std::string::npos ? buffer_.size() : newline + 1;
  size_t length = newline == std::string::npos ? buffer_.size() : newline;
  if (length > 0 && buffer_[length - 1] == '\r') --length;
  line->assign(buffer_, 0, length);
  buffer_.erase(0, consumed);
  offset_ += consumed;
  ++line_number_;
  return true;
}

std::string_view TrimSpace(std::string_view text) {
  while (!text.empty() && IsSpace(text.front())) text.remove_prefix(1);
  while (!text.empty() && IsSpace(text.back())) text.remove_suffix(1);
  return text;
}

std::optional<std::vector<int64_t>> ParseIntList(std::string_view text) {
  std::vector<int64_t> out;
  for (std::string_view token : Tokens(text)) {
    int64_t v = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
    out.push_back(v);
  }
  return out;
}

std::optional<std::vector<double>> ParseDoubleList(std::string_view text) {
  std::vector<double> out;
  for (std::string_view token : Tokens(text)) {
    double v = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
    out.push_back(v);
  }
  return out;
}

std::optional<int64_t> ParseOneInt(std::string_view text) {
  const std::optional<std::vector<int64_t>> v = ParseIntList(text);
  if (!v || v->size() != 1) return std::nullopt;
  return (*v)[0];
}

Status ParseIntField(const std::string& path, int line, std::string_view field, std::string_view value,
                     HeaderField<int64_t>* out) {
  *out = {ParseOneInt(value), line};
  if (out->value) return Status::Ok();
  return FieldError(path, line, field, "expected an integer, got '" + std::string(value) + "'");
}

std::string ResolveDataFile(const std::string& header_path, const std::string& name) {
  return !name.empty() && name.front() == '/' ? name : JoinPath(ParentDir(header_path), name);
}

Status MissingField(const std::string& path, int end_line, std::string_view field) {
  return FieldError(path, end_line, field, "missing (the header ends here)");
}

Status FieldError(const std::string& path, int line, std::string_view field, const std::string& what) {
  return Status::Corruption(path + ":" + std::to_string(line) + ": field '" + std::string(field) +
                            "': " + what);
}

Status UnsupportedAt(const std::string& path, int line, const std::string& what) {
  return Status::Unsupported(path + ":" + std::to_string(line) + ": " + what);
}

}  // namespace voxstore
