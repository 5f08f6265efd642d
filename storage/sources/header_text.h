// Text-header helpers shared by the NRRD and MetaImage parsers: a line reader over a ReadableFile
// that knows where each line ends (so attached data can start right after the header), number-list
// parsing, and the "file:line: field 'name': ..." error form.
//
// Internal to storage/sources. A HeaderLineReader borrows its file. Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voxstore/status.h"
#include "voxstore/file_system.h"

namespace voxstore {

class HeaderLineReader {
 public:
  // Headers longer than kMaxHeaderBytes are rejected (a binary file without a header end).
  static constexpr uint64_t kMaxHeaderBytes = 1 << 20;

  explicit HeaderLineReader(const ReadableFile* file) : file_(file) {}

  // Sets *line to the next line without its "\n" or "\r\n"; false at the end of the file.
  Result<bool> Next(std::string* line);
  // 1-based number of the line last returned (0 before the first).
  int line_number() const { return line_number_; }
  // Byte offset just past the line last returned: where data attached to the header starts.
  uint64_t offset() const { return offset_; }

 private:
  const ReadableFile* file_;
  std::string buffer_;  // bytes read from the file from offset_ on
  uint64_t offset_ = 0;
  int line_number_ = 0;
};

// A header field's parsed value and the line it came from.
template <typename T>
struct HeaderField {
  std::optional<T> value;
  int line = 0;
};

// Trims ASCII whitespace from both ends.
std::string_view TrimSpace(std::string_view text);
// Whitespace-separated integers / doubles ("nan" allowed); nullopt if any token is not a number.
std::optional<std::vector<int64_t>> ParseIntList(std::string_view text);
std::optional<std::vector<double>> ParseDoubleList(std::string_view text);
// Exactly one integer.
std::optional<int64_t> ParseOneInt(std::string_view text);

// Sets *out to the one integer in `value` (from `line`) or fails with a FieldError naming `field`.
Status ParseIntField(const std::string& path, int line, std::string_view field, std::string_view value,
                     HeaderField<int64_t>* out);

// A data file named in a header: absolute as given, else relative to the header's directory.
std::string ResolveDataFile(const std::string& header_path, const std::string& name);

// Corruption "<path>:<line>: field '<field>': <what>".
Status FieldError(const std::string& path, int line, std::string_view field, const std::string& what);
// FieldError(..., "missing (the header ends here)") at the header's last line.
Status MissingField(const std::string& path, int end_line, std::string_view field);
// Unsupported "<path>:<line>: <what>".
Status UnsupportedAt(const std::string& path, int line, const std::string& what);

}  // namespace voxstore
