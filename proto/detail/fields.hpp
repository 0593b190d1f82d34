// Internal helpers shared by the message parsers and formatters: number writers in the styles
// rcssserver3d uses, and readers for `(name value...)` fields of a parsed tree.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "proto/agent_messages.hpp"
#include "proto/result.hpp"
#include "proto/sexp.hpp"

namespace gs::proto::detail {

// ---- number writers ---------------------------------------------------------------------------

/// Appends `v` as printf("%.2f") would (the agent port's style; `-0.00` is kept).
void append_fixed2(std::string& out, double v);

/// The most characters write_fixed2 writes: a sign, 16 digits, the point and 2 decimals.
inline constexpr std::size_t kFixed2FastMax = 20;

/// "00" "01" ... "99": two decimal digits at a time.
inline constexpr char kDigitPairs[] =
    "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546474849"
    "5051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";

/// Writes `v` as printf("%.2f") would at `dst`, which has room for kFixed2FastMax characters,
/// and returns the end; for |v| >= 2^50, nan and inf it writes nothing and returns nullptr (the
/// caller uses append_fixed2 or std::to_chars for those).
/// NOTE: a perception carries some 130 numbers per message on average, and std::to_chars with a
/// precision (Ryu printf) costs about 40 ns each; this exact integer path costs a few. For
/// 2^-10 <= |v| < 2^50 the double is m * 2^-s with a 53-bit m and 3 <= s <= 62, so v * 100 =
/// (100 m) 2^-s exactly, with 100 m < 2^60: its integer part and remainder give the hundredths,
/// rounded half to even on the exact value as printf and std::to_chars do. Below 2^-10,
/// |v| * 100 < 0.1 rounds to 0 (the sign is kept: "-0.00"). agent_messages_test compares the two
/// over millions of values, ties and their neighbours included.
inline char* write_fixed2(char* dst, double v) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  const auto biased_exp = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased_exp >= 1023 + 50) return nullptr;
  std::uint64_t hundredths = 0;
  if (biased_exp >= 1023 - 10) {
    const std::uint64_t m = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
    const int shift = 1075 - biased_exp;  // v = m * 2^-shift, 3 <= shift <= 62
    const std::uint64_t x = m * 100;
    hundredths = x >> shift;
    const std::uint64_t rem = x & ((std::uint64_t{1} << shift) - 1);
    const std::uint64_t half = std::uint64_t{1} << (shift - 1);
    if (rem > half || (rem == half && (hundredths & 1) != 0)) ++hundredths;
  }
  std::uint64_t whole = hundredths / 100;
  // digits of the integer part, then write from the left
  int digits = 1;
  for (std::uint64_t w = whole; w >= 10; w /= 10) ++digits;
  char* p = dst;
  if ((bits >> 63) != 0) *p++ = '-';
  char* q = p + digits;
  char* const end = q + 3;
  std::memcpy(q + 1, kDigitPairs + 2 * (hundredths % 100), 2);
  q[0] = '.';
  while (whole >= 100) {
    q -= 2;
    std::memcpy(q, kDigitPairs + 2 * (whole % 100), 2);
    whole /= 100;
  }
  if (whole >= 10) {
    std::memcpy(q - 2, kDigitPairs + 2 * whole, 2);
  } else {
    q[-1] = static_cast<char>('0' + whole);
  }
  return end;
}

/// Appends `v` as printf("%g") would (the monitor port's style: `-8.74228e-08`, `0.042`, `-0`).
void append_g(std::string& out, double v);
/// Appends the shortest text that reads back to exactly `v`.
void append_shortest(std::string& out, double v);
/// Appends `v` with at most 6 decimals, trailing zeros and a trailing point dropped (`30`, `0.5`).
void append_decimal6(std::string& out, double v);
/// Appends an integer in decimal.
void append_int(std::string& out, long long v);

/// True when `text` can be written as one atom (non-empty; no parenthesis, whitespace, control byte).
[[nodiscard]] bool is_atom_text(std::string_view text);
/// Throws std::invalid_argument naming `what` when `text` cannot be written as one atom.
void require_atom_text(std::string_view text, std::string_view what);

// ---- field readers ------------------------------------------------------------------------------

/// An Error at `node` for `field`.
[[nodiscard]] Error error_at(SexpNode node, std::string_view field, std::string reason);

/// Reads the one number of `(name X)`; `field` names it in errors.
[[nodiscard]] Result<double> read_number(SexpNode list, std::string_view field);
/// Reads the one integer of `(name N)`.
[[nodiscard]] Result<int> read_integer(SexpNode list, std::string_view field);
/// Reads the one atom of `(name ATOM)`.
[[nodiscard]] Result<std::string_view> read_atom(SexpNode list, std::string_view field);
/// Reads the three numbers of `(name X Y Z)`.
[[nodiscard]] Result<Vec3> read_vec3(SexpNode list, std::string_view field);

}  // namespace gs::proto::detail
