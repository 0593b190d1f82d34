// The See against the real server, line by line: kick_see_rcss073.jsonl (UT Austin Villa's
// fixedKickAgent on rcssserver3d 0.7.3, its first 60 cycles: the init placement, the beam to the
// kick pose beside the ball, the head turning) is replayed open loop on a gaitswarm-sim, and
// every See must list the same objects and the same field lines in the same order, each line
// with the same begin and end point (the real server's vision noise aside). The lines are what
// the agent's localization matches; in another order or with swapped ends its head turned, its
// beam check failed and 9 of 10 kicks were thrown away (issue 23).
#include "sim_server/net/server.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <sstream>

#include "../support/proxy_replay.hpp"
#include "proto/agent_messages.hpp"

namespace proto = gs::proto;

namespace {

constexpr double deg = 180.0 / std::numbers::pi;

// the real server's noise: 0.15 deg (sigma) per angle, 0.1 % of the distance, and up to 5 mm of
// calibration error; a clipped end moves along its line with the angles
bool near(const proto::Polar& a, const proto::Polar& b) {
  return std::abs(a.distance - b.distance) <= 0.02 + 0.02 * a.distance && std::abs(a.theta - b.theta) * deg <= 1.0 &&
         std::abs(a.phi - b.phi) * deg <= 1.0;
}

std::string text(const proto::Polar& p) {
  std::ostringstream o;
  o << "(pol " << p.distance << " " << p.theta * deg << " " << p.phi * deg << ")";
  return o.str();
}

proto::Vision vision_of(const std::string& perception) {
  auto p = proto::parse_perception(perception);
  REQUIRE(p);
  REQUIRE(p.value().vision);
  return *p.value().vision;
}

}  // namespace

TEST_CASE("gaitswarm-sim's See lists the real server's objects and lines in its order and orientation",
          "[e2e][replay][vision]") {
  const auto rec = gs::testing::load_recording("kick_see_rcss073.jsonl");
  REQUIRE(rec.meta["server"].get<std::string>().find("rcssserver3d 0.7.3") == 0);
  gs::sim::WorldOptions world;
  world.ground_truth = true;
  world.ground_truth_ball = true;
  const auto got = gs::testing::replay_recording(gs::sim::make_sim_model(), rec, world);

  int sees = 0;
  int lines = 0;
  for (const auto& [cycle, recorded] : gs::testing::recorded_perceptions(rec.rows)) {
    if (recorded.find("(See") == std::string::npos) continue;
    REQUIRE(got.count(cycle) == 1);
    const proto::Vision want = vision_of(recorded);
    const proto::Vision have = vision_of(got.at(cycle));
    ++sees;
    INFO("cycle " << cycle);
    // landmarks and the ball: the same names in the same order
    REQUIRE(have.objects.size() == want.objects.size());
    for (std::size_t i = 0; i < want.objects.size(); ++i) {
      CHECK(have.objects[i].name == want.objects[i].name);
      CHECK(near(have.objects[i].pol, want.objects[i].pol));
    }
    // robots' parts (its own lower arms and feet): the same ones
    REQUIRE(have.players.size() == want.players.size());
    for (std::size_t i = 0; i < want.players.size(); ++i) {
      REQUIRE(have.players[i].parts.size() == want.players[i].parts.size());
      for (std::size_t k = 0; k < want.players[i].parts.size(); ++k)
        CHECK(have.players[i].parts[k].name == want.players[i].parts[k].name);
    }
    // the lines: as many, in the same order, each from the same begin to the same end
    REQUIRE(have.lines.size() == want.lines.size());
    for (std::size_t i = 0; i < want.lines.size(); ++i) {
      INFO("line " << i << ": real " << text(want.lines[i].begin) << " " << text(want.lines[i].end) << ", ours "
                   << text(have.lines[i].begin) << " " << text(have.lines[i].end));
      CHECK(near(have.lines[i].begin, want.lines[i].begin));
      CHECK(near(have.lines[i].end, want.lines[i].end));
      ++lines;
    }
  }
  CHECK(sees == 20);
  CHECK(lines > 200);

  // at the kick pose the halfway line crosses both sides of the image: the real server begins it
  // at the left edge's crossing (the edge order), not at its own begin point on the right
  const proto::Vision at_kick = vision_of(got.at(7));
  REQUIRE_FALSE(at_kick.lines.empty());
  CHECK(at_kick.lines[0].begin.theta * deg == Approx(60.0).margin(0.5));
  CHECK(at_kick.lines[0].end.theta * deg == Approx(-60.0).margin(0.5));
}
