#include "proto/sexp.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace gs::proto {
namespace {

// ---- byte classes ---------------------------------------------------------------------------

enum ByteClass : std::uint8_t { kAtom, kSpace, kOpen, kClose, kNul, kControl };

constexpr std::array<std::uint8_t, 256> make_classes() {
  std::array<std::uint8_t, 256> c{};
  for (int b = 0; b < 256; ++b) {
    // NOTE: bytes >= 0x80 are accepted inside atoms, so UTF-8 team names or say messages pass.
    if (b == 0) {
      c[b] = kNul;
    } else if (b == ' ' || b == '\t' || b == '\n' || b == '\r') {
      c[b] = kSpace;
    } else if (b == '(') {
      c[b] = kOpen;
    } else if (b == ')') {
      c[b] = kClose;
    } else if (b < 0x20 || b == 0x7f) {
      c[b] = kControl;
    } else {
      c[b] = kAtom;
    }
  }
  return c;
}
constexpr std::array<std::uint8_t, 256> kClasses = make_classes();

ByteClass class_of(char ch) { return static_cast<ByteClass>(kClasses[static_cast<unsigned char>(ch)]); }

Error error_at(std::size_t offset, std::string reason) { return Error{offset, {}, std::move(reason)}; }

std::string quoted(std::string_view text) {
  constexpr std::size_t kShown = 40;
  std::string out = "'";
  out.append(text.substr(0, kShown));
  if (text.size() > kShown) out += "...";
  out += "'";
  return out;
}

}  // namespace

// ---- node views -------------------------------------------------------------------------------

SexpNode::Iterator& SexpNode::Iterator::operator++() {
  index_ = tree_->nodes_[index_].end;
  return *this;
}

bool SexpNode::is_atom() const { return tree_->nodes_[index_].atom; }

std::string_view SexpNode::text() const {
  const auto& n = tree_->nodes_[index_];
  if (!n.atom) return {};
  return std::string_view(tree_->text_).substr(n.begin, n.length);
}

std::size_t SexpNode::size() const {
  const auto& n = tree_->nodes_[index_];
  return n.atom ? 0 : n.length;
}

SexpNode SexpNode::operator[](std::size_t i) const {
  auto it = begin();
  for (std::size_t k = 0; k < i; ++k) ++it;
  return *it;
}

std::string_view SexpNode::head() const {
  const auto& n = tree_->nodes_[index_];
  if (n.atom || n.length == 0) return {};
  return SexpNode(tree_, index_ + 1).text();
}

std::size_t SexpNode::offset() const { return tree_->nodes_[index_].begin; }

SexpNode::Iterator SexpNode::begin() const {
  const auto& n = tree_->nodes_[index_];
  return {tree_, n.atom ? n.end : index_ + 1};
}

SexpNode::Iterator SexpNode::end() const { return {tree_, tree_->nodes_[index_].end}; }

namespace {

// Reads a plain decimal ("-12.34", "0", "+5.") exactly when it has at most 15 significant
// digits and 22 decimals: then the digits form an integer below 2^53 and 10^decimals is exact,
// so one IEEE division gives the correctly rounded value, bit for bit what from_chars returns
// (Clinger's fast path). Anything else (exponents, long mantissas) goes to from_chars.
std::optional<double> fast_decimal(std::string_view t) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  std::size_t i = 0;
  const bool negative = !t.empty() && t[0] == '-';
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) i = 1;
  std::uint64_t mantissa = 0;
  int digits = 0;
  int decimals = 0;
  bool point = false;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (c >= '0' && c <= '9') {
      mantissa = mantissa * 10 + static_cast<std::uint64_t>(c - '0');
      if (mantissa != 0) ++digits;
      if (point) ++decimals;
      if (digits > 15 || decimals > 22) return std::nullopt;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      return std::nullopt;
    }
  }
  const std::size_t body = t.size() - (t.empty() || (t[0] != '-' && t[0] != '+') ? 0 : 1);
  if (body == 0 || body == (point ? 1u : 0u)) return std::nullopt;  // "", "-", "."
  const double v = static_cast<double>(mantissa) / kPow10[decimals];
  return negative ? -v : v;
}

}  // namespace

Result<double> SexpNode::to_double(std::string_view field) const {
  if (!is_atom()) return Error{offset(), std::string(field), "expected a number, got a list"};
  std::string_view t = text();
  if (auto fast = fast_decimal(t)) return *fast;
  std::string_view digits = (t.size() > 1 && t[0] == '+') ? t.substr(1) : t;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    return Error{offset(), std::string(field), "expected a number, got " + quoted(t)};
  }
  if (!std::isfinite(v)) return Error{offset(), std::string(field), "expected a finite number, got " + quoted(t)};
  return v;
}

Result<int> SexpNode::to_int(std::string_view field) const {
  if (!is_atom()) return Error{offset(), std::string(field), "expected an integer, got a list"};
  std::string_view t = text();
  std::string_view digits = (t.size() > 1 && t[0] == '+') ? t.substr(1) : t;
  int v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range) {
    return Error{offset(), std::string(field), "integer " + quoted(t) + " is out of range"};
  }
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    return Error{offset(), std::string(field), "expected an integer, got " + quoted(t)};
  }
  return v;
}

// ---- trees and the builder --------------------------------------------------------------------

std::size_t SexpTree::root_count() const {
  std::size_t n = 0;
  for (std::uint32_t i = 0; i < nodes_.size(); i = nodes_[i].end) ++n;
  return n;
}

SexpTree::Roots SexpTree::roots() const {
  return {SexpNode::Iterator(this, 0), SexpNode::Iterator(this, static_cast<std::uint32_t>(nodes_.size()))};
}

void SexpTree::clear() {
  text_.clear();
  nodes_.clear();
  open_.clear();
}

void SexpTree::note_child() {
  if (!open_.empty()) ++nodes_[open_.back()].length;
}

void SexpTree::open_list() {
  note_child();
  open_.push_back(static_cast<std::uint32_t>(nodes_.size()));
  nodes_.push_back(Node{static_cast<std::uint32_t>(text_.size()), 0, 0, false});
}

void SexpTree::close_list() {
  if (open_.empty()) throw std::logic_error("SexpTree::close_list: no list is open");
  nodes_[open_.back()].end = static_cast<std::uint32_t>(nodes_.size());
  open_.pop_back();
}

void SexpTree::add_atom(std::string_view text) {
  if (text.empty()) throw std::invalid_argument("SexpTree::add_atom: an atom cannot be empty");
  for (char ch : text) {
    if (class_of(ch) != kAtom) {
      throw std::invalid_argument("SexpTree::add_atom: " + quoted(text) +
                                  " holds a parenthesis, whitespace or control byte");
    }
  }
  if (open_.empty()) throw std::logic_error("SexpTree::add_atom: a top-level item must be a list");
  note_child();
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{static_cast<std::uint32_t>(text_.size()), static_cast<std::uint32_t>(text.size()),
                        index + 1, true});
  text_.append(text);
}

void SexpTree::append(SexpNode node) {
  if (node.is_atom()) {
    add_atom(node.text());
    return;
  }
  open_list();
  for (SexpNode child : node) append(child);
  close_list();
}

SexpTree SexpTree::copy_of(SexpNode list) {
  SexpTree t;
  t.append(list);
  return t;
}

bool operator==(const SexpTree& a, const SexpTree& b) {
  if (a.nodes_.size() != b.nodes_.size()) return false;
  for (std::size_t i = 0; i < a.nodes_.size(); ++i) {
    const auto& x = a.nodes_[i];
    const auto& y = b.nodes_[i];
    if (x.atom != y.atom || x.length != y.length || x.end != y.end) return false;
    if (x.atom && a.text_.compare(x.begin, x.length, b.text_, y.begin, y.length) != 0) return false;
  }
  return true;
}

// ---- parser -------------------------------------------------------------------------------

std::optional<Error> parse_sexp_into(std::string_view text, SexpTree& out, const SexpLimits& limits) {
  auto err = SexpTree::parse(text, out, limits);
  if (err) out.clear();
  return err;
}

std::optional<Error> SexpTree::parse(std::string_view text, SexpTree& out, const SexpLimits& limits) {
  out.clear();
  if (text.size() > limits.max_bytes) {
    return error_at(limits.max_bytes, "message of " + std::to_string(text.size()) + " bytes is above the limit of " +
                                          std::to_string(limits.max_bytes) + " bytes");
  }
  if (text.size() >= UINT32_MAX) return error_at(0, "message too long for 32-bit offsets");

  // atoms point into one copy of the message
  out.text_.assign(text);
  const char* p = out.text_.data();
  const std::size_t n = out.text_.size();

  // nodes and the stack of open lists are written through raw pointers into buffers that
  // only grow (every node starts at its own byte, so n bounds the node count)
  auto& nodes = out.nodes_;
  if (nodes.size() < n / 3 + 16) nodes.resize(n / 3 + 16);
  Node* node = nodes.data();
  std::uint32_t count = 0;
  const std::size_t max_open = std::min(limits.max_depth, n + 1);
  if (out.open_.size() < max_open) out.open_.resize(max_open);
  std::uint32_t* open = out.open_.data();
  std::size_t depth = 0;

  std::size_t i = 0;
  while (i < n) {
    const ByteClass c = class_of(p[i]);
    if (c == kSpace) {
      ++i;
      continue;
    }
    if (count == nodes.size()) {
      nodes.resize(nodes.size() * 2);
      node = nodes.data();
    }
    if (c == kAtom) {
      const std::size_t start = i;
      while (i < n && class_of(p[i]) == kAtom) ++i;
      if (depth == 0) {
        return error_at(start, "atom " + quoted(std::string_view(p + start, i - start)) + " outside a list");
      }
      ++node[open[depth - 1]].length;
      node[count] = Node(static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(i - start), count + 1, true);
      ++count;
    } else if (c == kOpen) {
      if (depth >= limits.max_depth) {
        return error_at(i, "lists nested deeper than the limit of " + std::to_string(limits.max_depth));
      }
      if (depth > 0) ++node[open[depth - 1]].length;
      open[depth++] = count;
      node[count] = Node(static_cast<std::uint32_t>(i), 0, 0, false);
      ++count;
      ++i;
    } else if (c == kClose) {
      if (depth == 0) return error_at(i, "unbalanced ')' with no open list");
      node[open[--depth]].end = count;
      ++i;
    } else if (c == kNul) {
      return error_at(i, "NUL byte in the message");
    } else {
      return error_at(i, "control byte " + std::to_string(static_cast<unsigned char>(p[i])) + " in the message");
    }
  }
  if (depth > 0) {
    return error_at(n, "message ends inside a list opened at offset " + std::to_string(node[open[depth - 1]].begin) +
                           " (" + std::to_string(depth) + " unclosed)");
  }
  // NOTE: shrinking never frees or touches memory; the next parse grows back without zeroing.
  nodes.resize(count);
  out.open_.clear();
  return std::nullopt;
}

Result<SexpTree> parse_sexp(std::string_view text, const SexpLimits& limits) {
  SexpTree tree;
  if (auto err = parse_sexp_into(text, tree, limits)) return std::move(*err);
  return tree;
}

// ---- printer ------------------------------------------------------------------------------

void print_sexp(SexpNode node, std::string& out) {
  if (node.is_atom()) {
    out.append(node.text());
    return;
  }
  out.push_back('(');
  bool first = true;
  for (SexpNode child : node) {
    if (!first) out.push_back(' ');
    first = false;
    print_sexp(child, out);
  }
  out.push_back(')');
}

void print_sexp(const SexpTree& tree, std::string& out) {
  if (tree.building()) throw std::logic_error("print_sexp: the tree has a list that is not closed");
  for (SexpNode root : tree.roots()) print_sexp(root, out);
}

std::string print_sexp(const SexpTree& tree) {
  std::string out;
  out.reserve(tree.node_count() * 6);
  print_sexp(tree, out);
  return out;
}

}  // namespace gs::proto
