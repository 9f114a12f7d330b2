// Status: how every fallible call in the library reports failure. No exceptions cross module
// boundaries; the C API turns a Status into a status code plus the message.
#pragma once

#include <string>
#include <utility>

namespace egp {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // caller passed something wrong (shape, pointer, option)
  kInvalidModel,     // the model file is corrupt, truncated or inconsistent
  kUnsupported,      // valid, but something we do not implement (op, attribute, dtype)
  kIoError,          // file could not be opened, read or written
  kOutOfMemory,
  kInternal,         // a bug or a failure of a dependency (XNNPACK)
};

const char* status_code_name(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok_status() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "invalid model: <message>"
  std::string to_string() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status invalid_argument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status invalid_model(std::string m) { return {StatusCode::kInvalidModel, std::move(m)}; }
inline Status unsupported(std::string m) { return {StatusCode::kUnsupported, std::move(m)}; }
inline Status io_error(std::string m) { return {StatusCode::kIoError, std::move(m)}; }
inline Status internal_error(std::string m) { return {StatusCode::kInternal, std::move(m)}; }

}  // namespace egp

#define EGP_RETURN_IF_ERROR(expr)            \
  do {                                       \
    ::egp::Status egp_status_ = (expr);      \
    if (!egp_status_.ok()) return egp_status_; \
  } while (0)
