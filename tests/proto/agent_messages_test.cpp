#include "proto/agent_messages.hpp"

#include <bit>
#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "proto/units.hpp"
#include "transcript.hpp"

using namespace gs::proto;
using gs::test::read_file;
using gs::test::read_transcript;
using gs::test::recorded;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const char* const kAgentFiles[] = {"agent_nao.txt", "agent_nao_hetero4.txt", "agent_nao_stock_realtime.txt"};

Perception parsed(const std::string& file, int seq) {
  auto p = parse_perception(recorded(file, "S2A", seq));
  REQUIRE(p.ok());
  return p.value();
}

}  // namespace

TEST_CASE("units convert in one place, keeping -0", "[unit][units]") {
  CHECK(deg_to_rad(90.0) == Approx(std::numbers::pi / 2));
  CHECK(rad_to_deg(std::numbers::pi) == Approx(180.0));
  CHECK(std::signbit(deg_to_rad(-0.0)));
  CHECK(rad_to_deg(deg_to_rad(-58.13)) == Approx(-58.13).epsilon(1e-15));
}

TEST_CASE("every recorded perception parses", "[unit][agent]") {
  for (const char* file : kAgentFiles) {
    for (const auto& r : read_transcript(file, "S2A")) {
      INFO(file << " message " << r.seq);
      auto p = parse_perception(r.message);
      REQUIRE(p.ok());
      const Perception& v = p.value();
      CHECK(v.time.has_value());
      CHECK(v.game.has_value());
      CHECK(v.gyros.size() == 1);
      CHECK(v.accels.size() == 1);
      CHECK(v.joints.size() == (std::string(file) == "agent_nao_hetero4.txt" ? 24u : 22u));
      CHECK(v.unknown.empty());
      // vision every third cycle, starting with the first message
      CHECK(v.vision.has_value() == (r.seq % 3 == 1));
    }
  }
}

TEST_CASE("message 1: the first vision, values checked by hand", "[unit][agent]") {
  const Perception p = parsed("agent_nao.txt", 1);
  CHECK(*p.time == 354.30);
  CHECK(p.game->play_mode == "BeforeKickOff");
  CHECK_FALSE(p.game->unum.has_value());
  CHECK(p.joints.front().name == "hj1");
  CHECK(p.joints.back().name == "llj6");
  REQUIRE(p.vision);
  const Vision& v = *p.vision;
  REQUIRE(v.objects.size() == 3);
  CHECK(v.objects[0].name == "F1L");
  CHECK(v.objects[0].pol.distance == 18.69);
  CHECK(v.objects[0].pol.theta == Approx(53.54 * kDeg));
  CHECK(v.objects[0].pol.phi == Approx(-4.96 * kDeg));
  CHECK(v.objects[2].name == "B");
  CHECK(v.objects[2].pol.phi == Approx(-58.13 * kDeg));
  REQUIRE(v.mypos);
  CHECK((*v.mypos)[0] == 0.0);
  CHECK(std::signbit((*v.mypos)[0]));  // -0.00
  CHECK((*v.mypos)[1] == -1.0);
  CHECK((*v.mypos)[2] == 1.64);
  CHECK(*v.myorien == Approx(std::numbers::pi / 2));
  CHECK((*v.ballpos)[2] == 0.04);
  REQUIRE(v.lines.size() == 9);
  CHECK(v.lines[0].begin.distance == 1.90);
  CHECK(v.lines[0].end.theta == Approx(-0.11 * kDeg));
  CHECK(v.players.empty());
}

TEST_CASE("message 3: the first GS after init carries unum and team, and ACC z is 29.42", "[unit][agent]") {
  const Perception p = parsed("agent_nao.txt", 3);
  CHECK(*p.game->unum == 1);
  CHECK(*p.game->team == Side::left);
  CHECK(p.game->score_left == 0);
  CHECK(p.game->game_time == 0.0);
  CHECK(p.accels[0].name == "torso");
  CHECK(p.accels[0].accel[2] == 29.42);
  CHECK(std::signbit(p.accels[0].accel[0]));
}

TEST_CASE("messages 4 and 5: a seen player, gyro and joint angles in SI", "[unit][agent]") {
  const Perception p4 = parsed("agent_nao.txt", 4);
  REQUIRE(p4.vision->players.size() == 1);
  const SeenPlayer& me = p4.vision->players[0];
  CHECK(me.team == "Probe");
  CHECK(*me.id == 1);
  REQUIRE(me.parts.size() == 2);
  CHECK(me.parts[0].name == "rlowerarm");
  CHECK(me.parts[0].pol.distance == 0.18);
  CHECK(me.parts[1].pol.theta == Approx(35.29 * kDeg));
  CHECK((*p4.vision->mypos)[0] == -5.0);
  CHECK((*p4.vision->mypos)[2] == 0.55);
  CHECK(p4.vision->objects.size() == 5);
  CHECK(p4.vision->lines.size() == 17);

  const Perception p5 = parsed("agent_nao.txt", 5);
  CHECK(p5.gyros[0].rate[0] == Approx(13.07 * kDeg));
  CHECK(p5.gyros[0].rate[2] == Approx(-14.77 * kDeg));
  CHECK(p5.joint("hj1")->angle == Approx(0.57 * kDeg));
  CHECK(p5.joint("llj3")->angle == Approx(-1.15 * kDeg));
  CHECK(p5.joint("nope") == nullptr);
}

TEST_CASE("message 7: foot forces, and the toes of type 4", "[unit][agent]") {
  const Perception p = parsed("agent_nao.txt", 7);
  REQUIRE(p.frps.size() == 2);
  const ForceResistance* rf = p.frp("rf");
  REQUIRE(rf);
  CHECK(rf->centre[1] == -0.08);
  CHECK(rf->force[2] == 115.80);
  CHECK(p.frp("lf")->force[2] == 99.67);

  const Perception t = parsed("agent_nao_hetero4.txt", 7);
  CHECK(t.frps.size() == 4);
  CHECK(t.frp("lf1")->force[2] == 75.87);
  CHECK(t.frp("rf1")->force[0] == -0.98);
  CHECK(t.joint("llj7") != nullptr);
}

TEST_CASE("formatting a parsed recording reproduces the recorded bytes", "[unit][agent]") {
  // NOTE: this holds for every server -> agent message of the three recordings: the value keeps
  // each number to far better than the 0.005 that %.2f needs, and -0.00 survives as -0.0.
  std::size_t n = 0;
  for (const char* file : kAgentFiles) {
    for (const auto& r : read_transcript(file, "S2A")) {
      INFO(file << " message " << r.seq);
      auto p = parse_perception(r.message);
      REQUIRE(p.ok());
      CHECK(format_perception(p.value()) == r.message);
      ++n;
    }
  }
  CHECK(n == 600);
}

TEST_CASE("a built perception formats as the server would and reads back", "[unit][agent]") {
  Perception p;
  p.time = 1.5;
  p.game = GameState{7, Side::right, 2, 3, 12.345, "PlayOn"};
  p.gyros.push_back({"torso", {deg_to_rad(10.0), 0.0, -0.0}});
  p.accels.push_back({"torso", {0.0, 0.0, 9.81}});
  p.joints.push_back({"hj1", deg_to_rad(45.0)});
  p.joints.push_back({"hj2", 0.0});
  p.joints.push_back({"llj5", 0.0});
  p.joints.push_back({"llj6", deg_to_rad(-3.0)});
  p.frps.push_back({"lf", {0.01, 0.02, -0.01}, {1.0, 2.0, 22.6}});
  p.vision = Vision{};
  p.vision->objects.push_back({"B", {2.0, deg_to_rad(-10.0), deg_to_rad(-20.0)}});
  p.vision->myorien = deg_to_rad(-90.0);
  p.hears.push_back({std::nullopt, 1.48, false, deg_to_rad(-30.0), "hello"});
  const std::string text = format_perception(p);
  CHECK(text ==
        "(time (now 1.50))(GS (unum 7) (team right) (sl 2) (sr 3) (t 12.35) (pm PlayOn))(hear 1.48 -30.00 hello)"
        "(GYR (n torso) (rt 10.00 0.00 -0.00))(ACC (n torso) (a 0.00 0.00 9.81))(HJ (n hj1) (ax 45.00))"
        "(HJ (n hj2) (ax 0.00))(See (B (pol 2.00 -10.00 -20.00)) (myorien -90.00))(HJ (n llj5) (ax 0.00))"
        "(FRP (n lf) (c 0.01 0.02 -0.01) (f 1.00 2.00 22.60))(HJ (n llj6) (ax -3.00))");
  auto back = parse_perception(text);
  REQUIRE(back.ok());
  CHECK(back.value().hears.at(0).direction == Approx(deg_to_rad(-30.0)));
  CHECK(back.value().frp("lf")->force[2] == 22.6);
  CHECK(*back.value().vision->myorien == Approx(-std::numbers::pi / 2));
}

TEST_CASE("a huge wire value formats in full and reads back", "[unit][agent]") {
  // found by the fuzzer: a 190-digit angle overflowed the number buffer and wrote garbage
  const std::string big = "-4" + std::string(189, '4') + ".00";
  auto p = parse_perception("(HJ (n hj1) (ax " + big + "))");
  REQUIRE(p.ok());
  const std::string text = format_perception(p.value());
  CHECK(text.size() > 200);
  CHECK(text.find('\0') == std::string::npos);
  auto back = parse_perception(text);
  REQUIRE(back.ok());
  CHECK(back.value().joints.at(0).angle == Approx(p.value().joints.at(0).angle).epsilon(1e-14));
  CHECK(format_commands({BeamCommand{1e300, -1e300, 0.0}}).size() > 600);
}

TEST_CASE("numbers are written exactly as %.2f writes them (std::to_chars as the reference)", "[property][agent]") {
  // NOTE: format_perception has its own exact writer for %.2f; (time (now T)) writes T unchanged
  auto expect = [](double v) {
    char buf[512];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
    return "(time (now " + std::string(buf, r.ptr) + "))";
  };
  Perception p;
  std::string out;
  std::size_t n = 0, bad = 0;
  auto check = [&](double v) {
    p.time = v;
    out.clear();
    format_perception(p, out);
    ++n;
    if (out != expect(v) && ++bad <= 10) FAIL_CHECK(std::to_string(v) << " (" << std::hexfloat << v << ") gives " << out);
  };
  // exact ties k/200 (x.xx5 written in binary is never exact, but 0.125 etc. are) and the
  // doubles next to them, where rounding the exact binary value matters
  for (long k = -300000; k <= 300000; ++k) {
    const double v = static_cast<double>(k) / 200.0;
    check(v);
    check(std::nextafter(v, 1e300));
    check(std::nextafter(v, -1e300));
    check(static_cast<double>(k) * 0.005);
  }
  for (double v : {0.125, 0.375, 0.625, 0.875, 2.5, 1.005, 1.015, 1.025, 1.035, 1.045, 2.675, 1e-300, 4.9e-324, 0.0049999,
                   0.005, 0.0050000001, 0.00999, 0.0, 1e15, 1e16, 1e22, 1e300, 1.7976931348623157e308})
    for (double s : {1.0, -1.0}) check(s * v);
  for (double v : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN()})
    check(v);
  // every power of two and its neighbours (the writer switches paths at 2^-10 and 2^50)
  for (int e = -1074; e <= 1023; ++e) {
    const double v = std::ldexp(1.0, e);
    for (double w : {v, std::nextafter(v, 0.0), std::nextafter(v, 1e308 * 10), 1.5 * v, 0.75 * v}) {
      check(w);
      check(-w);
    }
  }
  // random values: sensor-like ranges, every magnitude, random bit patterns
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> sensor(-400.0, 400.0);
  std::uniform_int_distribution<int> exponent(-40, 60);
  for (int i = 0; i < 300000; ++i) {
    check(sensor(rng));
    check(std::ldexp(sensor(rng), exponent(rng)));
  }
  for (int i = 0; i < 3000; ++i) check(std::bit_cast<double>(rng()));
  CHECK(bad == 0);
  CHECK(n > 3000000);
}

TEST_CASE("formatting into one reused string reproduces every recording, and appends to what it holds", "[unit][agent]") {
  std::vector<std::pair<Perception, std::string>> all;
  for (const char* file : kAgentFiles) {
    for (const auto& r : read_transcript(file, "S2A")) all.emplace_back(parse_perception(r.message).value(), r.message);
  }
  REQUIRE(all.size() == 600);
  std::string out;
  for (int pass = 0; pass < 2; ++pass) {  // forward, then backward: the string grows and shrinks
    for (std::size_t k = 0; k < all.size(); ++k) {
      const auto& [p, text] = all[pass == 0 ? k : all.size() - 1 - k];
      out.clear();
      format_perception(p, out);
      REQUIRE(out == text);
    }
  }
  out = "(prefix)";
  format_perception(all[3].first, out);
  CHECK(out == "(prefix)" + all[3].second);
  format_perception(all[4].first, out);
  CHECK(out == "(prefix)" + all[3].second + all[4].second);
}

TEST_CASE("a huge, infinite or nan value in mid-message leaves the rest of the message intact", "[unit][agent]") {
  auto fixed2 = [](double v) {
    char buf[512];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2).ptr);
  };
  Perception p = parse_perception("(AgentState (temp 48))").value();
  p.time = 1e20;
  p.gyros.push_back({"torso", {std::numeric_limits<double>::quiet_NaN(), 1.0e300, -std::numeric_limits<double>::infinity()}});
  p.joints.push_back({"hj1", -1e300});
  p.joints.push_back({"hj2", deg_to_rad(12.5)});
  p.vision = Vision{};
  p.vision->objects.push_back({"B", {2e100, 0.0, deg_to_rad(-1.0)}});
  p.vision->unknown.push_back(parse_sexp("(X weird)").value());
  p.joints.push_back({"llj6", 0.0});
  p.frps.push_back({"lf", {0.0, 0.0, 0.0}, {1.0, -2.0, 1e60}});
  const std::string expected = "(time (now " + fixed2(1e20) + "))(GYR (n torso) (rt " +
                               fixed2(rad_to_deg(std::numeric_limits<double>::quiet_NaN())) + " " + fixed2(rad_to_deg(1.0e300)) +
                               " " + fixed2(-std::numeric_limits<double>::infinity()) + "))(HJ (n hj1) (ax " +
                               fixed2(rad_to_deg(-1e300)) + "))(HJ (n hj2) (ax 12.50))(See (B (pol " + fixed2(2e100) +
                               " 0.00 -1.00)) (X weird))(FRP (n lf) (c 0.00 0.00 0.00) (f 1.00 -2.00 " + fixed2(1e60) +
                               "))(HJ (n llj6) (ax 0.00))(AgentState (temp 48))";
  CHECK(format_perception(p) == expected);
  std::string out(5000, 'x');  // a long string is appended to, not overwritten
  format_perception(p, out);
  CHECK(out == std::string(5000, 'x') + expected);
}

TEST_CASE("fuzzer finds: a parsed perception formats to text that parses back to it", "[unit][agent]") {
  // NOTE: tests/data/fuzz/README.md says where each input comes from
  for (const char* name : {"fuzz/perception-reformat-refused.txt"}) {
    CAPTURE(name);
    auto p = parse_perception(read_file(name));
    REQUIRE(p.ok());
    auto back = parse_perception(format_perception(p.value()));
    REQUIRE(back.ok());
    CHECK(back.value() == p.value());
  }
  // the first: a (P ...) with no (team T) has an empty team, which is left out, not written as (team )
  const Perception p = parse_perception(read_file("fuzz/perception-reformat-refused.txt")).value();
  REQUIRE(p.vision->players.size() == 2);
  CHECK(p.vision->players[1].team.empty());
  CHECK_THAT(format_perception(p), Catch::Contains(" (P (tellowerarm (pol 0.19 18.19 -23.14))) (mypos"));
}

TEST_CASE("hear, self or from a direction, with or without a team", "[unit][agent]") {
  auto p = parse_perception("(hear 12.30 self hi)(hear Probe 12.32 -45.5 there)").value();
  REQUIRE(p.hears.size() == 2);
  CHECK(p.hears[0].self);
  CHECK(p.hears[0].message == "hi");
  CHECK_FALSE(p.hears[1].self);
  CHECK(*p.hears[1].team == "Probe");
  CHECK(p.hears[1].direction == Approx(-45.5 * kDeg));
  CHECK(format_perception(p) == "(hear 12.30 self hi)(hear Probe 12.32 -45.50 there)");
}

TEST_CASE("unknown predicates are kept and skipped", "[unit][agent]") {
  auto p = parse_perception("(time (now 1.00))(AgentState (temp 48) (battery 75))(See (X weird) (B (pol 1 2 3)))").value();
  REQUIRE(p.unknown.size() == 1);
  CHECK(print_sexp(p.unknown[0]) == "(AgentState (temp 48) (battery 75))");
  const SexpNode state = *p.unknown[0].roots().begin();  // still a tree: its values can be read
  CHECK(state.head() == "AgentState");
  CHECK(state[2][1].to_int().value() == 75);
  CHECK(print_sexp(p.vision->unknown.at(0)) == "(X weird)");
  CHECK(p.vision->objects.at(0).name == "B");
  CHECK(format_perception(p) == "(time (now 1.00))(See (B (pol 1.00 2.00 3.00)) (X weird))(AgentState (temp 48) (battery 75))");
}

TEST_CASE("bad perceptor fields drop their item, noted with the field and the offset", "[unit][agent]") {
  struct Case {
    const char* text;
    const char* field;
    std::size_t offset;
  };
  const Case cases[] = {
      {"(HJ (n hj1) (ax abc))", "HJ.ax", 16},
      {"(HJ (n hj1))", "HJ.ax", 0},
      {"(HJ (n hj1) (ax 1 2))", "HJ.ax", 12},
      {"(HJ (n (x)) (ax 1))", "HJ.n", 7},
      {"(HJ (n) (ax 1))", "HJ.n", 4},  // an empty name
      {"(See (mypos))", "See.mypos", 5},
      {"(See stray (B (pol 1 2 3)))", "See", 5},
      {"(time (now))", "time.now", 6},
      {"(time (now 1.0))(GS (sl 0) (sr 0) (t 0.00) (pm X) (team middle))", "GS.team", 50},
      {"(GS (sl 1.5) (pm X))", "GS.sl", 8},
      {"(GS (sl 1))", "GS.pm", 0},
      {"(GYR (n torso) (rt 1 2))", "GYR.rt", 15},
      {"(ACC (n torso) (a 1 2 x))", "ACC.a", 22},
      {"(FRP (n lf) (c 0 0 0))", "FRP.f", 0},
      {"(See (B (pol 1 2)))", "See.pol", 8},
      {"(See (L (pol 1 2 3)))", "See.L", 5},
      {"(See (mypos 1 2 nan))", "See.mypos", 16},
      {"(See (P (team T) (id one)))", "See.P.id", 21},
      {"(hear 1.0 self)", "hear", 0},
      {"(hear x self hi)", "hear.time", 6},
  };
  for (const auto& c : cases) {
    CAPTURE(c.text);
    auto p = parse_perception(c.text);
    REQUIRE(p.ok());
    REQUIRE(p.value().skipped.size() == 1);
    CHECK(p.value().skipped[0].field == c.field);
    CHECK(p.value().skipped[0].offset == c.offset);
    // nothing of the bad item is kept (a good time before the GS, the good B after "stray" are)
    const Perception& v = p.value();
    const std::string text = c.text;
    CHECK((v.joints.empty() && v.gyros.empty() && v.accels.empty() && v.frps.empty() && v.hears.empty()));
    CHECK_FALSE(v.game);
    CHECK(v.time.has_value() == (text.find("(now 1.0)") != std::string::npos));
    if (v.vision) {
      CHECK((v.vision->lines.empty() && v.vision->players.empty() && !v.vision->mypos && v.vision->unknown.empty()));
      CHECK(v.vision->objects.size() == (text.find("(B (pol 1 2 3))") != std::string::npos ? 1u : 0u));
    }
  }
  // syntax errors are still errors, from the S-expression layer, with the offset
  auto trunc = parse_perception("(time (now 354.30))(GS (sl 0");
  REQUIRE_FALSE(trunc.ok());
  CHECK(trunc.error().offset == 28);
}

TEST_CASE("parse_perception_into reuses its value across cycles", "[unit][agent]") {
  Perception p;
  SexpTree scratch;
  REQUIRE_FALSE(parse_perception_into(recorded("agent_nao.txt", "S2A", 4), p, scratch));
  REQUIRE(p.vision);
  REQUIRE_FALSE(parse_perception_into(recorded("agent_nao.txt", "S2A", 5), p, scratch));
  CHECK_FALSE(p.vision.has_value());
  CHECK(p.joints.size() == 22);
  CHECK(p == parsed("agent_nao.txt", 5));
  REQUIRE_FALSE(parse_perception_into(recorded("agent_nao.txt", "S2A", 7), p, scratch));
  CHECK(p == parsed("agent_nao.txt", 7));
}

// ---- effectors ------------------------------------------------------------------------------

TEST_CASE("every recorded agent message parses into typed commands", "[unit][agent]") {
  for (const char* file : kAgentFiles) {
    for (const auto& r : read_transcript(file, "A2S")) {
      INFO(file << " message " << r.seq);
      auto c = parse_commands(r.message);
      REQUIRE(c.ok());
      for (const auto& cmd : c.value()) CHECK_FALSE(std::holds_alternative<UnknownCommand>(cmd));
    }
  }
  auto scene = parse_commands(recorded("agent_nao_hetero4.txt", "A2S", 0)).value();
  CHECK(std::get<SceneCommand>(scene.at(0)) == SceneCommand{"rsg/agent/nao/nao_hetero.rsg", 4});
  auto init = parse_commands(recorded("agent_nao.txt", "A2S", 1)).value();
  REQUIRE(init.size() == 2);
  CHECK(std::get<InitCommand>(init[0]) == InitCommand{1, "Probe"});
  CHECK(std::holds_alternative<SynCommand>(init[1]));
  auto beam = parse_commands(recorded("agent_nao.txt", "A2S", 2)).value();
  CHECK(std::get<BeamCommand>(beam.at(0)) == BeamCommand{-5.0, 0.0, 0.0});
  auto hinge = parse_commands(recorded("agent_nao.txt", "A2S", 3)).value();
  CHECK(std::get<HingeCommand>(hinge.at(0)) == HingeCommand{"he1", 0.5});
  CHECK(std::get<HingeCommand>(hinge.at(1)) == HingeCommand{"lle3", -1.0});
}

TEST_CASE("commands format as an agent sends them", "[unit][agent]") {
  // scene, init and beam come out byte for byte as recorded
  for (int seq : {0, 1, 2}) {
    const std::string m = recorded("agent_nao.txt", "A2S", seq);
    CHECK(format_commands(parse_commands(m).value()) == m);
  }
  CHECK(format_commands(parse_commands(recorded("agent_nao_hetero4.txt", "A2S", 0)).value()) ==
        "(scene rsg/agent/nao/nao_hetero.rsg 4)");
  // NOTE: the recording's agent wrote "-1.0"; we write the shortest text of the same double.
  CHECK(format_commands(parse_commands("(he1 0.5)(lle3 -1.0)(syn)").value()) == "(he1 0.5)(lle3 -1)(syn)");
  const std::vector<Command> cmds = {BeamCommand{-5.0, 0.25, deg_to_rad(30.0)}, SayCommand{"go"}, PassCommand{},
                                     HingeCommand{"rle7", 0.1}, UnknownCommand{parse_sexp("(foo 1)").value()}};
  CHECK(format_commands(cmds) == "(beam -5 0.25 30)(say go)(pass)(rle7 0.1)(foo 1)");
  CHECK_THROWS_AS(format_commands({SayCommand{"two words"}}), std::invalid_argument);
  CHECK_THROWS_AS(format_commands({InitCommand{1, ""}}), std::invalid_argument);
}

TEST_CASE("random effector messages round-trip exactly", "[property][agent]") {
  const auto seed = GENERATE(range<std::uint64_t>(1, 51));
  CAPTURE(seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> v(-7.0, 7.0);
  const char* names[] = {"he1", "he2", "lae1", "lae4", "rae3", "lle1", "lle6", "rle2", "lle7", "rle7"};
  std::vector<Command> cmds;
  for (const char* n : names) cmds.emplace_back(HingeCommand{n, v(rng)});
  cmds.emplace_back(SynCommand{});
  auto back = parse_commands(format_commands(cmds));
  REQUIRE(back.ok());
  CHECK(back.value() == cmds);
}

TEST_CASE("unknown commands are kept, bad ones are errors naming the field", "[unit][agent]") {
  auto c = parse_commands("(syn)(dance (style waltz))(he1 1)").value();
  REQUIRE(c.size() == 3);
  CHECK(print_sexp(std::get<UnknownCommand>(c[1]).tree) == "(dance (style waltz))");
  struct Case {
    const char* text;
    const char* field;
    std::size_t offset;
  };
  const Case cases[] = {
      {"(beam 1 2)", "beam", 0},
      {"(beam 1 y 0)", "beam.y", 8},
      {"(lle3 fast)", "lle3", 6},
      {"(init (unum x)(teamname A))", "init.unum", 12},
      {"(init (unum 1))", "init.teamname", 0},
      {"(scene a b)", "scene.robot_type", 9},
      {"(say)", "say.message", 0},
  };
  for (const auto& k : cases) {
    CAPTURE(k.text);
    auto r = parse_commands(k.text);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().field == k.field);
    CHECK(r.error().offset == k.offset);
  }
  CHECK_FALSE(parse_commands("(syn").ok());
}
