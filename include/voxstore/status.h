// Status and Result<T>: how every voxstore library reports failure.
//
// Errors are values (STYLE.md, practice 3). A Status is either OK or carries a code and a one-line
// message that names the thing and what was expected, e.g.
//   "store/t0003/bricks: chunk 17 checksum mismatch".
// Result<T> holds either a T or a non-OK Status. Both are [[nodiscard]]: ignoring one is a bug.
// Thread safety: plain values; distinct objects may be used from distinct threads.
#pragma once

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace voxstore {

class [[nodiscard]] Status {
 public:
  // Stored nowhere on disk; the code classifies failures for callers and tests.
  enum class Code { kOk, kInvalidArgument, kNotFound, kCorruption, kIOError, kUnsupported, kCancelled };

  Status() = default;  // OK
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string msg) { return Status(Code::kInvalidArgument, std::move(msg)); }
  static Status NotFound(std::string msg) { return Status(Code::kNotFound, std::move(msg)); }
  static Status Corruption(std::string msg) { return Status(Code::kCorruption, std::move(msg)); }
  static Status IOError(std::string msg) { return Status(Code::kIOError, std::move(msg)); }
  static Status Unsupported(std::string msg) { return Status(Code::kUnsupported, std::move(msg)); }
  static Status Cancelled(std::string msg) { return Status(Code::kCancelled, std::move(msg)); }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

  // Returns a copy whose message is "context: message" (for naming the file or field).
  Status WithContext(const std::string& context) const {
    return ok() ? *this : Status(code_, context + ": " + message_);
  }

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose, like absl::StatusOr
  Result(Status status) : status_(std::move(status)) { assert(!status_.ok()); }  // NOLINT

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & { assert(ok()); return *value_; }
  const T& value() const& { assert(ok()); return *value_; }
  T&& value() && { assert(ok()); return std::move(*value_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  // By value, so that `for (auto& x : *MakeList())` does not iterate a destroyed temporary.
  T operator*() && { return std::move(*this).value(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace voxstore

#define VOXSTORE_CONCAT_INNER(a, b) a##b
#define VOXSTORE_CONCAT(a, b) VOXSTORE_CONCAT_INNER(a, b)

// Returns early from the enclosing function when `expr` yields a non-OK Status. The variable name
// is unique per expansion, so the macro nests (e.g. inside a lambda passed to another use).
#define VOXSTORE_RETURN_IF_ERROR(expr) VOXSTORE_RETURN_IF_ERROR_IMPL(VOXSTORE_CONCAT(voxstore_status_, __COUNTER__), expr)
#define VOXSTORE_RETURN_IF_ERROR_IMPL(tmp, expr) \
  do {                                           \
    ::voxstore::Status tmp = (expr);             \
    if (!tmp.ok()) return tmp;                   \
  } while (0)

// VOXSTORE_ASSIGN_OR_RETURN(auto x, MakeX()): binds the value or returns the Status.
#define VOXSTORE_ASSIGN_OR_RETURN(lhs, expr) \
  VOXSTORE_ASSIGN_OR_RETURN_IMPL(VOXSTORE_CONCAT(voxstore_result_, __COUNTER__), lhs, expr)
#define VOXSTORE_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                                   \
  if (!tmp.ok()) return tmp.status();                  \
  lhs = std::move(tmp).value()
