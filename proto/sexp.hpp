// S-expressions as rcssserver3d writes them: a message is a sequence of top-level lists back to
// back, `(time (now 354.30))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))...`, whose atoms are
// names (`HJ`, `rsg/agent/nao/nao.rsg`) or numbers (`-0.00`, `-8.74228e-08`).
//
// SexpTree owns one such message as a flat, pre-order array of nodes plus one text buffer the
// atoms point into; SexpNode is a cheap view of one node. Parsing copies the input once and
// allocates nothing per atom, and a tree can be reused for the next message (parse_sexp_into).
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proto/result.hpp"

namespace gs::proto {

class SexpTree;

/// Limits the parser enforces before trusting its input.
struct SexpLimits {
  std::size_t max_depth = 64;        ///< deepest list nesting accepted (a top-level list is depth 1)
  std::size_t max_bytes = 1u << 20;  ///< longest message accepted, bytes (1 MiB)
};

/// A read-only view of one node (an atom or a list) of a SexpTree. Valid while the tree lives
/// and is not modified.
class SexpNode {
 public:
  /// Iterates over the children of a list, in order.
  class Iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = SexpNode;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = SexpNode;

    /// A singular iterator; only assignable.
    Iterator() = default;
    /// The iterator at node `index` of `tree`.
    Iterator(const SexpTree* tree, std::uint32_t index) : tree_(tree), index_(index) {}
    /// The node at the current position.
    SexpNode operator*() const { return {tree_, index_}; }
    /// Moves to the next sibling (skipping the current node's subtree, O(1)).
    Iterator& operator++();
    /// Moves to the next sibling and returns the old position.
    Iterator operator++(int) {
      Iterator old = *this;
      ++*this;
      return old;
    }
    /// True when both point at the same node of the same tree.
    bool operator==(const Iterator& other) const { return index_ == other.index_; }

   private:
    const SexpTree* tree_ = nullptr;
    std::uint32_t index_ = 0;
  };

  /// The view of node `index` of `tree` (parsers and SexpTree::roots hand these out).
  SexpNode(const SexpTree* tree, std::uint32_t index) : tree_(tree), index_(index) {}

  /// True for an atom, false for a list.
  [[nodiscard]] bool is_atom() const;
  /// True for a list (possibly empty), false for an atom.
  [[nodiscard]] bool is_list() const { return !is_atom(); }
  /// The atom's text; empty for a list.
  [[nodiscard]] std::string_view text() const;
  /// The number of children of a list; 0 for an atom.
  [[nodiscard]] std::size_t size() const;
  /// The i-th child of a list (O(i)); i must be below size().
  [[nodiscard]] SexpNode operator[](std::size_t i) const;
  /// The text of the first child when it is an atom (the predicate name, e.g. "HJ"), else "".
  [[nodiscard]] std::string_view head() const;
  /// The byte offset of the node in the parsed text (an atom's first character or a list's '(').
  [[nodiscard]] std::size_t offset() const;

  /// Reads an atom as a finite decimal number (`12`, `-0.00`, `+1.5`, `-8.74228e-08`).
  /// @param field names the value in the error (e.g. "HJ.ax").
  /// @returns the number, or an Error with the offset and the text found when the node is a list,
  ///          not a number, or not finite.
  [[nodiscard]] Result<double> to_double(std::string_view field = {}) const;
  /// Reads an atom as a decimal integer that fits in an int (`0`, `-3`, `+7`).
  /// @returns the integer, or an Error with the offset and the text found when the node is a
  ///          list, not an integer, or out of range.
  [[nodiscard]] Result<int> to_int(std::string_view field = {}) const;

  /// The first child of a list (equal to end() for an atom or an empty list).
  [[nodiscard]] Iterator begin() const;
  /// One past the last child.
  [[nodiscard]] Iterator end() const;
  /// The node's position in its tree's pre-order array.
  [[nodiscard]] std::uint32_t index() const { return index_; }

 private:
  const SexpTree* tree_;
  std::uint32_t index_;
};

/// A parsed or built message: zero or more top-level expressions (the roots) in a flat array.
/// Build one with open_list/add_atom/close_list or parse_sexp. Two trees compare equal when
/// they have the same roots with the same structure and atom texts.
class SexpTree {
 public:
  /// The number of top-level expressions.
  [[nodiscard]] std::size_t root_count() const;
  /// All top-level expressions, in order: `for (SexpNode root : tree.roots())`.
  struct Roots {
    SexpNode::Iterator first, last;
    [[nodiscard]] SexpNode::Iterator begin() const { return first; }
    [[nodiscard]] SexpNode::Iterator end() const { return last; }
  };
  [[nodiscard]] Roots roots() const;
  /// The total number of nodes (atoms and lists).
  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }
  /// True while a list opened by open_list is not yet closed.
  [[nodiscard]] bool building() const { return !open_.empty(); }

  /// Empties the tree, keeping its memory for the next message.
  void clear();
  /// Starts a new list as the next child of the innermost open list (or as a new root).
  void open_list();
  /// Closes the innermost open list; throws std::logic_error when none is open.
  void close_list();
  /// Appends an atom to the innermost open list. Throws std::invalid_argument when `text` is
  /// empty or holds a parenthesis, whitespace or a control byte (it could not be printed and read
  /// back), and std::logic_error when no list is open (top-level items are lists).
  void add_atom(std::string_view text);

  /// True when both trees hold the same roots with the same shape and atom texts.
  friend bool operator==(const SexpTree& a, const SexpTree& b);

  /// Appends a copy of `node` and its subtree (from any tree) to the innermost open list, or as
  /// a new root. Throws std::logic_error for an atom with no list open.
  void append(SexpNode node);
  /// A tree holding a copy of one list (and its subtree) as its only root.
  [[nodiscard]] static SexpTree copy_of(SexpNode list);

 private:
  friend class SexpNode;
  friend std::optional<Error> parse_sexp_into(std::string_view, SexpTree&, const SexpLimits&);
  static std::optional<Error> parse(std::string_view text, SexpTree& out, const SexpLimits& limits);

  struct Node {
    // NOTE: no member initializers, so that the parser can resize its buffer without zeroing it.
    Node() {}  // NOLINT: deliberately leaves the members uninitialized
    Node(std::uint32_t b, std::uint32_t l, std::uint32_t e, bool a) : begin(b), length(l), end(e), atom(a) {}
    std::uint32_t begin;   // atom: offset of its text in text_; list: offset of its '('
    std::uint32_t length;  // atom: text length; list: number of children
    std::uint32_t end;     // index one past this node's subtree
    bool atom;
  };
  void note_child();

  std::string text_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> open_;  // indices of the lists being built
};

/// Parses a message into `out`, replacing what it held (its memory is reused).
/// @param text the message bytes (without the length prefix).
/// @param out receives the roots; it is left empty on error.
/// @param limits the nesting depth and message size caps.
/// @returns nothing on success, else an Error with the byte offset and the reason (unbalanced
///          parenthesis, atom outside a list, NUL or control byte, too deep, too long).
[[nodiscard]] std::optional<Error> parse_sexp_into(std::string_view text, SexpTree& out,
                                                   const SexpLimits& limits = {});

/// Parses a message into a new tree; see parse_sexp_into for the errors. Never throws on bad
/// input (only std::bad_alloc).
[[nodiscard]] Result<SexpTree> parse_sexp(std::string_view text, const SexpLimits& limits = {});

/// Writes the tree in the server's compact form: single spaces between the items of a list and
/// nothing between top-level expressions. parse_sexp(print_sexp(t)) == t for every tree t.
/// Throws std::logic_error when the tree still has an open list (a caller bug).
[[nodiscard]] std::string print_sexp(const SexpTree& tree);
/// Appends the tree in compact form to `out`; throws like print_sexp(tree).
void print_sexp(const SexpTree& tree, std::string& out);
/// Appends one node (and its subtree) in compact form to `out`.
void print_sexp(SexpNode node, std::string& out);

}  // namespace gs::proto
