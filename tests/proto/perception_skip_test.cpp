// The skip rule of proto/agent_messages.hpp on recorded real-server text: an unusable value drops
// the one item that holds it, the rest of the perception is what the unmodified message gives.
#include "proto/agent_messages.hpp"

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include "transcript.hpp"

using namespace gs::proto;
using gs::test::recorded;

// ---- allocation counter (this test program only) ---------------------------------------------

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr const char* kFile = "agent_nao_unusable.txt";

Perception parsed(int seq) {
  auto p = parse_perception(recorded(kFile, "S2A", seq));
  REQUIRE(p.ok());
  return p.value();
}

// the offset of the atom holding the first byte where `a` and `b` differ
std::size_t changed_atom(const std::string& a, const std::string& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  while (i > 0 && b[i - 1] != ' ' && b[i - 1] != '(') --i;
  return i;
}

template <class T>
void erase_at(std::vector<T>& v, std::size_t i) {
  REQUIRE(i < v.size());
  v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
}

}  // namespace

TEST_CASE("an unusable value in a recorded perception drops only the item that holds it", "[unit][agent]") {
  const std::string original = recorded(kFile, "S2A", 1);
  const Perception base = parsed(1);
  REQUIRE(base.skipped.empty());
  REQUIRE(base.vision);
  REQUIRE(base.vision->lines.size() == 17);
  REQUIRE(base.vision->objects.size() == 5);
  REQUIRE(base.vision->players.at(0).parts.size() == 2);
  REQUIRE(base.vision->objects[2].name == "F1R");
  REQUIRE(base.joints.at(12).name == "rlj3");

  struct Case {
    int seq;
    const char* field;
    const char* token;                      // the text the reason quotes
    std::function<void(Perception&)> drop;  // what the variant loses against the original
  };
  const Case cases[] = {
      {2, "See.L.pol", "nan", [](Perception& p) { erase_at(p.vision->lines, 2); }},
      {3, "See.pol", "inf", [](Perception& p) { erase_at(p.vision->objects, 2); }},  // F1R
      {4, "See.mypos", "-nan", [](Perception& p) { p.vision->mypos.reset(); }},
      {5, "GYR.rt", "0x1p3", [](Perception& p) { erase_at(p.gyros, 0); }},
      {6, "See.P.pol", "NaN", [](Perception& p) { erase_at(p.vision->players[0].parts, 0); }},
      {7, "HJ.ax", "-inf", [](Perception& p) { erase_at(p.joints, 12); }},  // rlj3
      {8, "See.ballpos", nullptr, [](Perception& p) { p.vision->ballpos.reset(); }},
  };
  for (const auto& c : cases) {
    CAPTURE(c.seq);
    const std::string text = recorded(kFile, "S2A", c.seq);
    auto r = parse_perception(text);
    REQUIRE(r.ok());
    Perception got = r.value();
    // one note: the field, the offending atom (or the list missing a value) and its offset
    REQUIRE(got.skipped.size() == 1);
    const Error& why = got.skipped[0];
    CHECK(why.field == c.field);
    if (c.token) {
      CHECK(why.offset == changed_atom(original, text));
      CHECK(text.substr(why.offset, std::string(c.token).size()) == c.token);
      CHECK_THAT(why.reason, Catch::Contains(std::string("'") + c.token + "'"));
    } else {
      CHECK(why.offset == text.find("(ballpos"));
      CHECK(why.reason == "expected 3 values, got 2");
    }
    // everything else is what the unmodified message gives
    Perception want = base;
    c.drop(want);
    got.skipped.clear();
    CHECK(got == want);
  }
}

TEST_CASE("four unusable values in one message: four notes in message order, the rest intact", "[unit][agent]") {
  const Perception base = parsed(1);
  Perception p = parsed(9);
  REQUIRE(p.skipped.size() == 4);
  CHECK(p.skipped[0].field == "GYR.rt");
  CHECK(p.skipped[1].field == "See.pol");
  CHECK(p.skipped[2].field == "See.mypos");
  CHECK(p.skipped[3].field == "See.L.pol");
  CHECK(p.skipped[3].message().find("expected a finite number, got 'nan'") != std::string::npos);
  for (std::size_t i = 1; i < p.skipped.size(); ++i) CHECK(p.skipped[i - 1].offset < p.skipped[i].offset);
  Perception want = base;
  erase_at(want.gyros, 0);
  erase_at(want.vision->objects, 2);
  want.vision->mypos.reset();
  erase_at(want.vision->lines, 2);
  p.skipped.clear();
  CHECK(p == want);
}

TEST_CASE("every spelling of a non-finite or unreadable number drops its item", "[unit][agent]") {
  for (const char* v : {"nan", "-nan", "+nan", "NaN", "NAN", "inf", "-inf", "+inf", "Inf", "infinity", "-Infinity",
                        "1e400", "-1e400", "abc", "1.2.3", "0x10", "--1", "1e", "."}) {
    CAPTURE(v);
    auto p = parse_perception(std::string("(HJ (n hj1) (ax 1.00))(HJ (n hj2) (ax ") + v + "))(See (B (pol " + v +
                              " 1 2)) (F1L (pol 1 2 3)))");
    REQUIRE(p.ok());
    REQUIRE(p.value().skipped.size() == 2);
    CHECK(p.value().skipped[0].field == "HJ.ax");
    CHECK(p.value().skipped[1].field == "See.pol");
    REQUIRE(p.value().joints.size() == 1);
    CHECK(p.value().joints[0].name == "hj1");
    REQUIRE(p.value().vision->objects.size() == 1);
    CHECK(p.value().vision->objects[0].name == "F1L");
  }
}

TEST_CASE("a player loses one bad part, or the whole player for a bad team or id", "[unit][agent]") {
  auto p = parse_perception(
               "(See (P (team A) (id 1) (head (pol 1 2 nan)) (lfoot (pol 1 2 3)))"
               " (P (team B) (head (pol nan 2 3)) (id x) (lfoot (pol 1 2 3)))"
               " (P (team C) (rfoot (pol 4 5 6)) (wave 1 2)))")
               .value();
  const Vision& v = *p.vision;
  REQUIRE(v.players.size() == 2);
  CHECK(v.players[0].team == "A");
  REQUIRE(v.players[0].parts.size() == 1);
  CHECK(v.players[0].parts[0].name == "lfoot");
  CHECK(v.players[1].team == "C");  // B went: its id is not a number (and its head's note with it)
  CHECK(v.players[1].parts.size() == 1);
  REQUIRE(p.skipped.size() == 3);
  CHECK(p.skipped[0].field == "See.P.pol");
  CHECK(p.skipped[1].field == "See.P.id");
  CHECK(p.skipped[2].field == "See.P");
}

TEST_CASE("a malformed S-expression still fails the whole message", "[unit][agent]") {
  const std::string good = recorded(kFile, "S2A", 2);  // with its nan, a good S-expression
  CHECK(parse_perception(good).ok());
  CHECK_FALSE(parse_perception(good.substr(0, good.size() - 1)).ok());  // unbalanced
  CHECK_FALSE(parse_perception(good + ")").ok());
  CHECK_FALSE(parse_perception(good, SexpLimits{64, good.size() - 1}).ok());    // too long
  CHECK_FALSE(parse_perception("(See (B (pol nan\x01 1 2)))").ok());            // control byte
  CHECK_FALSE(parse_perception("(See (L (pol 1 2 3) (pol 1 2 3))) nan").ok());  // atom outside a list
}

TEST_CASE("parse_perception_into forgets old notes and allocates nothing on a repeat", "[unit][agent]") {
  Perception p;
  SexpTree scratch;
  REQUIRE_FALSE(parse_perception_into(recorded(kFile, "S2A", 9), p, scratch));
  CHECK(p.skipped.size() == 4);
  REQUIRE_FALSE(parse_perception_into(recorded(kFile, "S2A", 1), p, scratch));
  CHECK(p.skipped.empty());
  CHECK(p == parsed(1));

  // NOTE: a message without players: a seen player's parts are a vector of their own, which
  // is built anew each time
  const std::string vision = recorded("agent_nao.txt", "S2A", 1);
  const std::string plain = recorded("agent_nao.txt", "S2A", 2);
  g_allocations = 0;
  g_counting = true;
  CHECK(parse_perception(vision).ok());
  g_counting = false;
  CHECK(g_allocations > 0);  // the counter counts: a new value allocates
  for (const std::string* m : {&vision, &plain}) {
    REQUIRE_FALSE(parse_perception_into(*m, p, scratch));
    g_allocations = 0;
    g_counting = true;
    const auto e = parse_perception_into(*m, p, scratch);
    g_counting = false;
    CHECK_FALSE(e);
    CHECK(g_allocations == 0);
  }
}
