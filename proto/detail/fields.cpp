#include "proto/detail/fields.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace gs::proto::detail {

// ---- number writers ---------------------------------------------------------------------------

namespace {

// NOTE: 512 bytes hold any double in every format used here; the longest, fixed with 6
// decimals of -1.8e308, is 317 characters.
constexpr std::size_t kNumberBuffer = 512;

template <class... Args>
void append_chars(std::string& out, Args... args) {
  char buf[kNumberBuffer];
  const auto r = std::to_chars(buf, buf + sizeof buf, args...);
  if (r.ec != std::errc()) throw std::logic_error("append_chars: number buffer too small");
  out.append(buf, r.ptr);
}

}  // namespace

void append_fixed2(std::string& out, double v) {
  char buf[kFixed2FastMax];
  if (char* end = write_fixed2(buf, v)) {
    out.append(buf, end);
  } else {
    append_chars(out, v, std::chars_format::fixed, 2);
  }
}

void append_g(std::string& out, double v) { append_chars(out, v, std::chars_format::general, 6); }

void append_shortest(std::string& out, double v) { append_chars(out, v); }

void append_int(std::string& out, long long v) { append_chars(out, v); }

void append_decimal6(std::string& out, double v) {
  char buf[kNumberBuffer];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6);
  if (r.ec != std::errc()) throw std::logic_error("append_decimal6: number buffer too small");
  char* end = r.ptr;
  // drop trailing zeros, then a trailing point
  while (end > buf && end[-1] == '0') --end;
  if (end > buf && end[-1] == '.') --end;
  out.append(buf, end);
}

bool is_atom_text(std::string_view text) {
  if (text.empty()) return false;
  for (char ch : text) {
    const auto b = static_cast<unsigned char>(ch);
    if (b <= 0x20 || b == 0x7f || ch == '(' || ch == ')') return false;
  }
  return true;
}

void require_atom_text(std::string_view text, std::string_view what) {
  if (!is_atom_text(text)) {
    throw std::invalid_argument(std::string(what) + " '" + std::string(text) +
                                "' cannot be written as one atom (empty, or holds a parenthesis, "
                                "whitespace or control byte)");
  }
}

// ---- field readers ------------------------------------------------------------------------------

Error error_at(SexpNode node, std::string_view field, std::string reason) {
  return Error{node.offset(), std::string(field), std::move(reason)};
}

namespace {
Result<SexpNode> single_value(SexpNode list, std::string_view field) {
  if (!list.is_list()) return error_at(list, field, "expected a list, got an atom");
  if (list.size() != 2) {
    return error_at(list, field, "expected 1 value, got " + std::to_string(list.size() == 0 ? 0 : list.size() - 1));
  }
  return list[1];
}
}  // namespace

Result<double> read_number(SexpNode list, std::string_view field) {
  auto v = single_value(list, field);
  if (!v) return v.error();
  return v.value().to_double(field);
}

Result<int> read_integer(SexpNode list, std::string_view field) {
  auto v = single_value(list, field);
  if (!v) return v.error();
  return v.value().to_int(field);
}

Result<std::string_view> read_atom(SexpNode list, std::string_view field) {
  auto v = single_value(list, field);
  if (!v) return v.error();
  if (!v.value().is_atom()) return error_at(v.value(), field, "expected a name, got a list");
  return v.value().text();
}

Result<Vec3> read_vec3(SexpNode list, std::string_view field) {
  if (!list.is_list()) return error_at(list, field, "expected a list, got an atom");
  if (list.size() != 4) {
    return error_at(list, field, "expected 3 values, got " + std::to_string(list.size() == 0 ? 0 : list.size() - 1));
  }
  Vec3 v{};
  auto it = list.begin();
  for (int i = 0; i < 3; ++i) {
    ++it;
    auto x = (*it).to_double(field);
    if (!x) return x.error();
    v[static_cast<std::size_t>(i)] = x.value();
  }
  return v;
}

}  // namespace gs::proto::detail
