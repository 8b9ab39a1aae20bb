#pragma once
// Result<T>: the value of an operation that can fail on user input, or a message saying what failed
// (which file, element or parameter, and why). Nothing in the engine throws across its API or aborts.
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace needlesteer::engine {

struct Error {
  std::string message;
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const std::string& error() const { return std::get<Error>(data_).message; }

 private:
  std::variant<T, Error> data_;
};

// Status: a Result without a value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error.message)) {}  // NOLINT(google-explicit-constructor)
  static Status success() { return {}; }
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const std::string& error() const { return *error_; }

 private:
  std::optional<std::string> error_;
};

inline Error makeError(std::string message) { return Error{std::move(message)}; }

// User text (a key, a value) as a message quotes it: at most 80 bytes, a longer one cut and its size
// given (a 50 MB key was once echoed whole).
inline std::string shownInMessage(const std::string& text) {
  constexpr std::size_t kShown = 80;
  if (text.size() <= kShown) return text;
  return text.substr(0, kShown - 20) + "... (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace needlesteer::engine
