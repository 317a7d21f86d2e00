// Operating errors as values: a message that names where (file:line, record and byte
// offset, key) and why. Library code returns these; only cli/ prints them.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace adit {

struct Error {
  std::string message;  // "FILE:LINE: what is wrong" or "FILE: record N at byte B: why"
};

// A value or an error. Small on purpose: C++17 has no std::expected.
template <class T>
class Outcome {
 public:
  Outcome(T value) : data_(std::move(value)) {}         // NOLINT: implicit by design
  Outcome(Error error) : data_(std::move(error)) {}     // NOLINT: implicit by design
  bool ok() const { return std::holds_alternative<T>(data_); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const Error& error() const { return std::get<Error>(data_); }

 private:
  std::variant<T, Error> data_;
};

// An operation with no value: nullopt means success.
using Status = std::optional<Error>;

}  // namespace adit
