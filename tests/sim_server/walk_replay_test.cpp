// Dynamics and protocol timing against the real server in a fast closed-loop walk: the
// recording walk_forward_rcss073.jsonl (UT Austin Villa's walk on rcssserver3d 0.7.3: every
// message both ways each cycle, the trainer commands at the cycle they were applied) is replayed
// open loop on a gaitswarm-sim over loopback, as /work/shared/tools/replay_walk.py does it, and
// what the server sent back is compared with what the real one sent.
#include "sim_server/net/server.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "proto/agent_messages.hpp"
#include "../support/proxy_replay.hpp"

namespace proto = gs::proto;

namespace {

constexpr double deg = 180.0 / std::numbers::pi;

using gs::testing::Recording;
using gs::testing::RecordedRow;

Recording load() { return gs::testing::load_recording("walk_forward_rcss073.jsonl"); }

std::map<int, std::string> perceptions(const std::vector<RecordedRow>& rows) {
  return gs::testing::recorded_perceptions(rows);
}

// a gaitswarm-sim in sync mode with ground truth (the recording's profile)
std::map<int, std::string> replay(const gs::sim::SimModel& model, const Recording& rec) {
  gs::sim::WorldOptions w;
  w.ground_truth = true;
  return gs::testing::replay_recording(model, rec, w);
}

struct Rms {
  double sum = 0.0;
  int n = 0;
  void add(double e) {
    sum += e * e;
    ++n;
  }
  [[nodiscard]] double value() const { return n > 0 ? std::sqrt(sum / n) : 0.0; }
};

// replay_walk.py's figures over the walk (PlayOn to the end of the run)
struct Figures {
  Rms joints_deg, frp_sum_n, path_m;
  double travel_rec = 0.0, travel_replay = 0.0;
  int identical = 0;
};

double frp_sum(const proto::Perception& p) {
  double f = 0.0;
  for (const auto& s : p.frps) f += s.force[2];
  return f;
}

Figures compare(const Recording& rec, const std::map<int, std::string>& got) {
  const auto ref = perceptions(rec.rows);
  int playon = 0;
  for (const RecordedRow& r : rec.rows)
    if (r.dir == "m2s" && r.text.find("PlayOn") != std::string::npos) playon = r.cycle;
  const int end = rec.meta["run_end_cycle"].get<int>();
  Figures f;
  std::optional<double> x0_rec, x1_rec, x0_rep, x1_rep;
  for (const auto& [k, text] : ref) {
    auto it = got.find(k);
    if (it == got.end()) continue;
    if (it->second.substr(it->second.find("))") + 2) == text.substr(text.find("))") + 2)) ++f.identical;
    if (k < playon || k > end) continue;
    auto r = proto::parse_perception(text);
    auto g = proto::parse_perception(it->second);
    REQUIRE(r);
    REQUIRE(g);
    for (const auto& j : r.value().joints) {
      const auto* gj = g.value().joint(j.name);
      REQUIRE(gj != nullptr);
      f.joints_deg.add((j.angle - gj->angle) * deg);
    }
    f.frp_sum_n.add(frp_sum(r.value()) - frp_sum(g.value()));
    const auto& rv = r.value().vision;
    const auto& gv = g.value().vision;
    if (rv && rv->mypos) {
      if (!x0_rec) x0_rec = (*rv->mypos)[0];
      x1_rec = (*rv->mypos)[0];
    }
    if (gv && gv->mypos) {
      if (!x0_rep) x0_rep = (*gv->mypos)[0];
      x1_rep = (*gv->mypos)[0];
    }
    if (rv && rv->mypos && gv && gv->mypos)
      f.path_m.add(std::hypot((*rv->mypos)[0] - (*gv->mypos)[0], (*rv->mypos)[1] - (*gv->mypos)[1]));
    else if (rv && rv->mypos)
      f.path_m.add(1.0);  // a See the replay lacks counts as a metre off
  }
  REQUIRE(x0_rec);
  f.travel_rec = *x1_rec - *x0_rec;
  f.travel_replay = x0_rep ? *x1_rep - *x0_rep : 0.0;
  return f;
}

bool within_bounds(const Figures& f) {
  return f.joints_deg.value() <= 2.0 && f.frp_sum_n.value() <= 10.0 && f.path_m.value() <= 0.05 &&
         std::abs(f.travel_replay - f.travel_rec) <= 0.1 * f.travel_rec;
}

}  // namespace

TEST_CASE("a fast closed-loop walk recorded on rcssserver3d replays the same on gaitswarm-sim", "[e2e][replay]") {
  const Recording rec = load();
  REQUIRE(rec.meta["server"].get<std::string>().find("rcssserver3d 0.7.3") == 0);
  const auto got = replay(gs::sim::make_sim_model(), rec);
  const Figures f = compare(rec, got);
  WARN("walk replay over the walk: joints " << f.joints_deg.value() << " deg RMS, FRP sum " << f.frp_sum_n.value()
                                            << " N RMS, torso path " << 100.0 * f.path_m.value() << " cm RMS, "
                                            << f.travel_replay << " m travelled (recording " << f.travel_rec
                                            << " m); " << f.identical << " of " << perceptions(rec.rows).size()
                                            << " perceptions byte-identical but for the time");
  CHECK(f.joints_deg.n == 22 * (653 - 152 + 1));
  CHECK(f.path_m.n > 160);
  CHECK(f.travel_rec == Approx(5.73).margin(0.01));
  // the aims: 2 deg, 10 N, 5 cm, 10 %
  CHECK(f.joints_deg.value() <= 2.0);
  CHECK(f.frp_sum_n.value() <= 10.0);
  CHECK(f.path_m.value() <= 0.05);
  CHECK(f.travel_replay == Approx(f.travel_rec).epsilon(0.10));
  // and what it is today: the recording's two decimals, nearly (so a drift shows at once)
  CHECK(f.joints_deg.value() < 0.05);
  CHECK(f.frp_sum_n.value() < 0.5);
  CHECK(f.path_m.value() < 0.005);
  CHECK(f.identical > 200);
}

TEST_CASE("the walk replay notices a weaker motor or a cycle of extra latency", "[e2e][replay]") {
  const Recording rec = load();
  SECTION("a weaker motor (5 N m instead of 10)") {
    auto model = gs::sim::make_sim_model();
    model.robots.joint.max_force = 5.0;
    CHECK_FALSE(within_bounds(compare(rec, replay(model, rec))));
  }
  SECTION("commands acting a cycle later") {
    auto model = gs::sim::make_sim_model();
    model.world.action_delay_cycles = 2;
    CHECK_FALSE(within_bounds(compare(rec, replay(model, rec))));
  }
}
