#include "proto/sexp.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "transcript.hpp"

using gs::proto::parse_sexp;
using gs::proto::print_sexp;
using gs::proto::SexpLimits;
using gs::proto::SexpNode;
using gs::proto::SexpTree;

namespace {

// a random atom from the characters the server's names and numbers use, plus a few more
std::string random_atom(std::mt19937_64& rng) {
  static const std::string alphabet =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./+:*#'\"!?=<>,;[]{}~@$%^&|\\\xc3\xa9";
  std::uniform_int_distribution<std::size_t> len(1, 8);
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::string a;
  const std::size_t n = len(rng);
  for (std::size_t i = 0; i < n; ++i) a.push_back(alphabet[pick(rng)]);
  return a;
}

void random_list(std::mt19937_64& rng, SexpTree& t, int depth) {
  std::uniform_int_distribution<int> children(0, 6);
  std::bernoulli_distribution nested(depth < 8 ? 0.35 : 0.0);
  t.open_list();
  const int n = children(rng);
  for (int i = 0; i < n; ++i) {
    if (nested(rng)) {
      random_list(rng, t, depth + 1);
    } else {
      t.add_atom(random_atom(rng));
    }
  }
  t.close_list();
}

SexpTree random_tree(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  SexpTree t;
  std::uniform_int_distribution<int> roots(1, 5);
  const int n = roots(rng);
  for (int i = 0; i < n; ++i) random_list(rng, t, 1);
  return t;
}

}  // namespace

TEST_CASE("random trees survive print then parse unchanged", "[property][sexp]") {
  const auto seed = GENERATE(range<std::uint64_t>(1, 201));
  CAPTURE(seed);
  const SexpTree t = random_tree(seed);
  const std::string text = print_sexp(t);
  CAPTURE(text);
  auto back = parse_sexp(text);
  REQUIRE(back.ok());
  CHECK(back.value() == t);
  CHECK(print_sexp(back.value()) == text);
}

TEST_CASE("equality sees a changed atom or a changed shape", "[unit][sexp]") {
  auto a = parse_sexp("(a (b c))");
  auto b = parse_sexp("(a (b d))");
  auto c = parse_sexp("(a (b) c)");
  auto d = parse_sexp("(a (b c))(x)");
  REQUIRE((a.ok() && b.ok() && c.ok() && d.ok()));
  CHECK_FALSE(a.value() == b.value());
  CHECK_FALSE(a.value() == c.value());
  CHECK_FALSE(a.value() == d.value());
  CHECK(a.value() == parse_sexp(" (a\t(b\n c) )\r\n").value());
}

TEST_CASE("a real perception parses into its lists and prints back byte for byte", "[unit][sexp]") {
  // every server -> agent message is written in the compact form, so print(parse(m)) == m
  for (const char* file : {"agent_nao.txt", "agent_nao_hetero4.txt", "agent_nao_stock_realtime.txt"}) {
    for (const auto& r : gs::test::read_transcript(file, "S2A")) {
      INFO(file << " message " << r.seq);
      auto t = parse_sexp(r.message);
      REQUIRE(t.ok());
      CHECK(print_sexp(t.value()) == r.message);
    }
  }
  // message 3 of agent_nao.txt, read by hand
  auto t = parse_sexp(gs::test::recorded("agent_nao.txt", "S2A", 3)).value();
  CHECK(t.root_count() == 2 + 2 + 22);  // time, GS, GYR, ACC and 22 joints
  auto it = t.roots().begin();
  SexpNode time = *it;
  CHECK(time.head() == "time");
  CHECK(time[1].head() == "now");
  CHECK(time[1][1].to_double().value() == 354.34);
  SexpNode gs = *++it;
  CHECK(gs.size() == 7);
  CHECK(gs[1][1].to_int().value() == 1);
  CHECK(gs[2][1].text() == "left");
  SexpNode acc = *++ ++it;
  CHECK(acc.head() == "ACC");
  CHECK(acc[2][3].to_double().value() == 29.42);
  CHECK(std::signbit(acc[2][1].to_double().value()));  // "-0.00"
}

TEST_CASE("monitor messages parse, with %g numbers and nodes without spaces", "[unit][sexp]") {
  for (const auto& r : gs::test::read_transcript("monitor.txt", "S2M")) {
    INFO("monitor message " << r.seq);
    auto t = parse_sexp(r.message);
    REQUIRE(t.ok());
    CHECK(t.value().root_count() == 3);
  }
  auto t = parse_sexp("(nd(nd (SLT -8.74228e-08 1.91069e-15 -0)))").value();
  SexpNode slt = (*t.roots().begin())[1][1];
  CHECK(slt.head() == "SLT");
  CHECK(slt[1].to_double().value() == Approx(-8.74228e-08).epsilon(1e-12));
  CHECK(slt[2].to_double().value() == Approx(1.91069e-15).epsilon(1e-12));
  CHECK(std::signbit(slt[3].to_double().value()));
}

TEST_CASE("atoms read as numbers or report the offset and the text", "[unit][sexp]") {
  auto t = parse_sexp("(x 12 -0.00 +1.5 -8.74228e-08 abc 1.2.3 nan inf 1e999 (l) 7.5 99999999999999999999)").value();
  SexpNode x = *t.roots().begin();
  CHECK(x[1].to_int().value() == 12);
  CHECK(x[1].to_double().value() == 12.0);
  CHECK(x[2].to_double().value() == 0.0);
  CHECK(x[3].to_double().value() == 1.5);
  CHECK(x[4].to_double().value() == -8.74228e-08);
  auto bad = x[5].to_double("HJ.ax");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().offset == 30);
  CHECK(bad.error().field == "HJ.ax");
  CHECK_THAT(bad.error().message(), Catch::Contains("offset 30") && Catch::Contains("'abc'"));
  CHECK_FALSE(x[6].to_double().ok());
  CHECK_THAT(x[7].to_double().error().reason, Catch::Contains("finite"));
  CHECK_FALSE(x[8].to_double().ok());
  CHECK_FALSE(x[9].to_double().ok());  // out of range
  CHECK_THAT(x[10].to_double().error().reason, Catch::Contains("list"));
  CHECK_THAT(x[11].to_int().error().reason, Catch::Contains("'7.5'"));
  CHECK_FALSE(x[12].to_int().ok());  // does not fit 64 bits
}

TEST_CASE("decimal atoms read bit for bit as strtod reads them", "[property][sexp]") {
  const auto seed = GENERATE(range<std::uint64_t>(1, 21));
  CAPTURE(seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mag(-12.0, 12.0);
  std::uniform_int_distribution<int> decimals(0, 20);
  std::bernoulli_distribution neg(0.5);
  for (int i = 0; i < 500; ++i) {
    char buf[128];
    const double v = (neg(rng) ? -1.0 : 1.0) * std::pow(10.0, mag(rng));
    const int d = decimals(rng);
    std::snprintf(buf, sizeof buf, i % 5 == 0 ? "%.*e" : "%.*f", d, v);
    SexpTree t;
    t.open_list();
    t.add_atom(buf);
    t.close_list();
    const auto got = (*t.roots().begin())[0].to_double();
    REQUIRE(got.ok());
    const double want = std::strtod(buf, nullptr);
    INFO(buf);
    CHECK(std::memcmp(&got.value(), &want, sizeof want) == 0);
  }
}

TEST_CASE("malformed input gives an error with the offset, never a crash", "[unit][sexp]") {
  struct Case {
    std::string text;
    std::size_t offset;
    const char* reason;
  };
  const Case cases[] = {
      {"(a (b c)", 8, "opened at offset 0"},
      {"(a))", 3, "unbalanced"},
      {")", 0, "unbalanced"},
      {"(a)b", 3, "outside a list"},
      {"abc", 0, "outside a list"},
      {std::string("(a\0b)", 5), 2, "NUL"},
      {"(a \x01)", 3, "control byte 1"},
      {"(time (now 354.30))(GS (sl 0", 28, "opened at offset 23"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    auto r = parse_sexp(c.text);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().offset == c.offset);
    CHECK_THAT(r.error().reason, Catch::Contains(c.reason));
  }
  // a real message cut anywhere parses exactly when the cut closes every list, and otherwise
  // reports the end of the text as the place the message stopped
  const std::string m = gs::test::recorded("agent_nao.txt", "S2A", 4);
  int depth = 0;
  for (std::size_t cut = 1; cut < m.size(); ++cut) {
    depth += m[cut - 1] == '(' ? 1 : m[cut - 1] == ')' ? -1 : 0;
    auto r = parse_sexp(std::string_view(m).substr(0, cut));
    CAPTURE(cut);
    REQUIRE(r.ok() == (depth == 0));
    if (!r.ok()) CHECK(r.error().offset == cut);
  }
  // empty input has no roots
  auto empty = parse_sexp("  ");
  REQUIRE(empty.ok());
  CHECK(empty.value().root_count() == 0);
}

TEST_CASE("nesting depth and message size are capped, configurably", "[unit][sexp]") {
  const auto nested = [](std::size_t depth) { return std::string(depth, '(') + "x" + std::string(depth, ')'); };
  CHECK(parse_sexp(nested(64)).ok());
  auto deep = parse_sexp(nested(65));
  REQUIRE_FALSE(deep.ok());
  CHECK(deep.error().offset == 64);
  CHECK_THAT(deep.error().reason, Catch::Contains("limit of 64"));
  CHECK_FALSE(parse_sexp(nested(100000)).ok());

  SexpLimits shallow;
  shallow.max_depth = 2;
  CHECK(parse_sexp("((a))", shallow).ok());
  CHECK(parse_sexp("(((a)))", shallow).error().offset == 2);

  const std::string big = "(" + std::string((1u << 20) - 2, 'a') + ")";
  CHECK(parse_sexp(big).ok());
  auto too_big = parse_sexp(big + "()");
  REQUIRE_FALSE(too_big.ok());
  CHECK_THAT(too_big.error().reason, Catch::Contains("1048578 bytes") && Catch::Contains("limit of 1048576"));
  SexpLimits small;
  small.max_bytes = 10;
  CHECK(parse_sexp("(abcdefgh)", small).ok());
  CHECK_FALSE(parse_sexp("(abcdefghi)", small).ok());
}

TEST_CASE("a tree is reused across parses and cleared on error", "[unit][sexp]") {
  SexpTree t;
  REQUIRE_FALSE(gs::proto::parse_sexp_into("(a (b c))(d)", t));
  CHECK(t.root_count() == 2);
  CHECK(t.node_count() == 7);  // (a, a, (b c), b, c, (d, d
  REQUIRE_FALSE(gs::proto::parse_sexp_into("(x)", t));
  CHECK(print_sexp(t) == "(x)");
  CHECK(gs::proto::parse_sexp_into("(x", t).has_value());
  CHECK(t.node_count() == 0);
}

TEST_CASE("the builder refuses atoms that could not be read back", "[unit][sexp]") {
  SexpTree t;
  CHECK_THROWS_AS(t.add_atom("top"), std::logic_error);
  t.open_list();
  CHECK_THROWS_AS(t.add_atom(""), std::invalid_argument);
  CHECK_THROWS_AS(t.add_atom("a b"), std::invalid_argument);
  CHECK_THROWS_AS(t.add_atom("a)"), std::invalid_argument);
  CHECK_THROWS_AS(print_sexp(t), std::logic_error);
  t.add_atom("HJ");
  t.open_list();
  t.close_list();
  t.close_list();
  CHECK_THROWS_AS(t.close_list(), std::logic_error);
  CHECK(print_sexp(t) == "(HJ ())");
}

TEST_CASE("a subtree copies into a tree of its own", "[unit][sexp]") {
  auto t = parse_sexp("(See (B (pol 1 2 3)) (L (pol 4 5 6) (pol 7 8 9)))").value();
  SexpNode line = (*t.roots().begin())[2];
  const SexpTree copy = SexpTree::copy_of(line);
  CHECK(print_sexp(copy) == "(L (pol 4 5 6) (pol 7 8 9))");
  CHECK(copy == parse_sexp("(L (pol 4 5 6) (pol 7 8 9))").value());
  SexpTree built;
  built.open_list();
  built.add_atom("wrap");
  built.append(line);
  built.append(line[0]);
  built.close_list();
  CHECK(print_sexp(built) == "(wrap (L (pol 4 5 6) (pol 7 8 9)) L)");
  SexpTree empty;
  CHECK_THROWS_AS(empty.append(line[0]), std::logic_error);
}
