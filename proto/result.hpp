// The error value every proto parser returns instead of throwing on bad peer input.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <variant>

namespace gs::proto {

/// What was wrong with some input and where: the byte offset into the parsed text (0 when the
/// input has no byte positions, e.g. a JSON field), the field (e.g. "HJ.ax", "fitness"; may be
/// empty) and a sentence saying what was expected and what was found.
struct Error {
  std::size_t offset = 0;
  std::string field;
  std::string reason;
  bool operator==(const Error&) const = default;

  /// One line for logs: "offset 12, field HJ.ax: expected a number, got 'abc'".
  [[nodiscard]] std::string message() const {
    std::string out = "offset " + std::to_string(offset);
    if (!field.empty()) out += ", field " + field;
    out += ": " + reason;
    return out;
  }
};

/// Either a value or an Error. Parsers return it; nothing in proto throws on bad input.
template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}         // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}     // NOLINT: implicit by design

  /// True when the result holds a value.
  [[nodiscard]] bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  /// The value; throws std::bad_variant_access when the result holds an error (a caller bug).
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }

  /// The error; throws std::bad_variant_access when the result holds a value (a caller bug).
  [[nodiscard]] const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace gs::proto
