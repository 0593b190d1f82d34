// Internal helpers shared by the message parsers and formatters: number writers in the styles
// rcssserver3d uses, and readers for `(name value...)` fields of a parsed tree.
#pragma once

#include <string>
#include <string_view>

#include "proto/agent_messages.hpp"
#include "proto/result.hpp"
#include "proto/sexp.hpp"

namespace gs::proto::detail {

// ---- number writers ---------------------------------------------------------------------------

/// Appends `v` as printf("%.2f") would (the agent port's style; `-0.00` is kept).
void append_fixed2(std::string& out, double v);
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
