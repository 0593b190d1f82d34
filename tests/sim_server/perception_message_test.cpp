// The per-cycle path from the physics' perception to the wire text: to_message into a reused
// proto::Perception (with its PerceptionSpare) and format_perception into a reused string must
// give the bytes of the fresh path and of the real server, whatever the reused values held.
#include "sim_server/net/perception_message.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "../proto/transcript.hpp"
#include "sim_server/physics/world.hpp"

using namespace gs;
using gs::test::read_transcript;

namespace {

const std::array<std::string, 2> kTeams{"Probe", "Opponent"};

Eigen::Vector3d eigen(const proto::Vec3& v) { return {v[0], v[1], v[2]}; }
sim::physics::Polar polar(const proto::Polar& p) { return {p.distance, p.theta, p.phi}; }

// A recorded message as the physics and the game would have reported it, and whom its GS announces.
struct Rebuilt {
  sim::physics::Perception perception;
  sim::game::GameState game;
  std::optional<sim::net::Identity> announce;
};

Rebuilt rebuild(const proto::Perception& w, const model::RobotType& type) {
  Rebuilt r;
  sim::physics::Perception& s = r.perception;
  REQUIRE(w.time);
  REQUIRE(w.game);
  REQUIRE(w.hears.empty());
  REQUIRE(w.unknown.empty());
  s.time = *w.time;
  const auto mode = sim::game::play_mode_from_name(w.game->play_mode);
  REQUIRE(mode);
  r.game.play_mode = *mode;
  r.game.game_time = w.game->game_time;
  r.game.score_left = w.game->score_left;
  r.game.score_right = w.game->score_right;
  if (w.game->unum) {
    REQUIRE(w.game->team);
    r.announce = sim::net::Identity{*w.game->unum, *w.game->team == proto::Side::left ? sim::physics::Team::left : sim::physics::Team::right};
  }
  REQUIRE(w.gyros.size() == 1);
  REQUIRE(w.accels.size() == 1);
  s.gyro = eigen(w.gyros[0].rate);
  s.acc = eigen(w.accels[0].accel);
  REQUIRE(w.joints.size() <= type.joints.size());
  for (std::size_t i = 0; i < w.joints.size(); ++i) {
    REQUIRE(w.joints[i].name == type.joints[i].perceptor);  // the model's order is the server's
    s.joint_angles.push_back(w.joints[i].angle);
  }
  for (const auto& f : w.frps) s.frp.push_back({f.name, eigen(f.centre), eigen(f.force)});
  if (w.vision) {
    sim::physics::VisionSense& v = s.vision.emplace();
    REQUIRE(w.vision->unknown.empty());
    for (const auto& o : w.vision->objects) v.objects.push_back({o.name, polar(o.pol)});
    for (const auto& p : w.vision->players) {
      REQUIRE((p.team == kTeams[0] || p.team == kTeams[1]));
      REQUIRE(p.id);
      sim::physics::SeenPlayer& sp = v.players.emplace_back();
      sp.team = p.team == kTeams[0] ? sim::physics::Team::left : sim::physics::Team::right;
      sp.unum = *p.id;
      for (const auto& part : p.parts) sp.parts.push_back({part.name, polar(part.pol)});
    }
    for (const auto& l : w.vision->lines) v.lines.push_back({polar(l.begin), polar(l.end)});
    if (w.vision->mypos) v.my_pos = eigen(*w.vision->mypos);
    v.my_orien = w.vision->myorien;
    if (w.vision->ballpos) v.ball_pos = eigen(*w.vision->ballpos);
  }
  return r;
}

// Leaves stale content in every part of a reused value that to_message must overwrite or clear.
void dirty(proto::Perception& p, sim::net::PerceptionSpare& spare) {
  const proto::SexpTree junk = proto::parse_sexp("(stale (x 1))").value();
  p.time = -1.0;
  p.hears.push_back({std::string("Stale"), 9.0, false, 1.0, "stale"});
  p.unknown.push_back(junk);
  p.gyros.push_back({"stale", {1.0, 2.0, 3.0}});
  p.frps.push_back({"lf", {1.0, 1.0, 1.0}, {5.0, 5.0, 5.0}});
  p.joints.push_back({"stale", 1.0});
  if (p.game) p.game->unum = 99;
  for (std::optional<proto::Vision>* v : {&p.vision, &spare.vision}) {
    if (!*v) continue;
    (*v)->unknown.push_back(junk);
    (*v)->objects.push_back({"F9X", {1.0, 2.0, 3.0}});
    (*v)->players.push_back({"Stale", 42, {{"head", {1.0, 1.0, 1.0}}}});
    (*v)->lines.push_back({{1.0, 1.0, 1.0}, {2.0, 2.0, 2.0}});
    (*v)->mypos = proto::Vec3{9.0, 9.0, 9.0};
    (*v)->myorien = 1.0;
    (*v)->ballpos = proto::Vec3{9.0, 9.0, 9.0};
  }
}

// The server's per-agent state of the reuse path.
struct Reused {
  proto::Perception wire;
  sim::net::PerceptionSpare spare;
  std::string out;

  const std::string& send(const sim::physics::Perception& p, const sim::game::GameState& game, const model::RobotType& type,
                          const std::optional<sim::net::Identity>& announce, std::vector<proto::Hear> hears = {}) {
    sim::net::to_message(p, game, type, announce, kTeams, wire, &spare);
    wire.hears.swap(hears);
    out.clear();
    proto::format_perception(wire, out);
    return out;
  }
};

std::string fresh(const sim::physics::Perception& p, const sim::game::GameState& game, const model::RobotType& type,
                  const std::optional<sim::net::Identity>& announce, std::vector<proto::Hear> hears = {}) {
  proto::Perception w = sim::net::to_message(p, game, type, announce, kTeams);
  w.hears = std::move(hears);
  return proto::format_perception(w);
}

}  // namespace

TEST_CASE("recorded perceptions, rebuilt as the physics', give the real server's bytes through one reused value",
          "[unit][wire]") {
  struct File {
    const char* name;
    int type;
  };
  const File files[] = {{"agent_nao.txt", 0}, {"agent_nao_hetero4.txt", 4}, {"agent_nao_stock_realtime.txt", 0}};
  struct Message {
    Rebuilt rebuilt;
    const model::RobotType* type;
    std::string text;
  };
  std::vector<Message> all;
  for (const File& f : files) {
    const model::RobotType& type = model::nao_models().type(f.type);
    for (const auto& r : read_transcript(f.name, "S2A")) {
      INFO(f.name << " message " << r.seq);
      auto parsed = proto::parse_perception(r.message);
      REQUIRE(parsed.ok());
      all.push_back({rebuild(parsed.value(), type), &type, r.message});
    }
  }
  REQUIRE(all.size() == 600);
  std::size_t sees = 0, frps = 0, announced = 0;
  for (const Message& m : all) {
    sees += m.rebuilt.perception.vision ? 1 : 0;
    frps += m.rebuilt.perception.frp.empty() ? 0 : 1;
    announced += m.rebuilt.announce ? 1 : 0;
  }
  // the recordings vary in everything the reused value must follow
  CHECK(sees == 201);
  CHECK(frps > 100);
  CHECK(frps < 600);
  CHECK(announced == 3);

  Reused agent;
  for (int pass = 0; pass < 3; ++pass) {  // forward, backward, forward again with stale content left in
    for (std::size_t k = 0; k < all.size(); ++k) {
      const Message& m = all[pass == 1 ? all.size() - 1 - k : k];
      INFO("pass " << pass << " message " << k);
      if (pass == 2) dirty(agent.wire, agent.spare);
      sim::net::to_message(m.rebuilt.perception, m.rebuilt.game, *m.type, m.rebuilt.announce, kTeams, agent.wire, &agent.spare);
      REQUIRE(agent.wire == sim::net::to_message(m.rebuilt.perception, m.rebuilt.game, *m.type, m.rebuilt.announce, kTeams));
      agent.out.clear();
      proto::format_perception(agent.wire, agent.out);
      REQUIRE(agent.out == m.text);
      REQUIRE(fresh(m.rebuilt.perception, m.rebuilt.game, *m.type, m.rebuilt.announce) == m.text);
    }
  }
}

TEST_CASE("a stepped world's perceptions give the same bytes reused as fresh, hears and announcements included",
          "[unit][wire]") {
  const sim::physics::SimModel model = sim::physics::make_sim_model();
  sim::physics::World world(model);
  std::vector<sim::physics::RobotId> ids;
  for (int i = 0; i < 4; ++i) {
    ids.push_back(world.add_robot(i == 3 ? 4 : 0, i % 2 == 0 ? sim::physics::Team::left : sim::physics::Team::right, i + 1));
    const double a = 2.0 * std::numbers::pi * i / 4.0;
    world.reset_robot(ids.back(), 2.0 * std::cos(a), 2.0 * std::sin(a), a + std::numbers::pi);
  }
  world.set_robot_position(ids[1], {0.0, 2.0, 1.2});  // in the air: no FRP until it lands
  using sim::game::PlayMode;
  const PlayMode modes[] = {PlayMode::before_kick_off, PlayMode::play_on, PlayMode::goal_left,
                            PlayMode::direct_free_kick_right};
  sim::game::GameState game;
  std::vector<Reused> agents(ids.size());
  std::size_t sees = 0, no_frp = 0, frp = 0, seen_players = 0;
  for (int c = 0; c < 40; ++c) {
    game.play_mode = modes[(c / 5) % 4];
    game.score_left = c / 10;
    world.step();
    for (std::size_t i = 0; i < ids.size(); ++i) {
      INFO("cycle " << c << " robot " << i);
      const sim::physics::Perception& p = world.perception(ids[i]);
      sees += p.vision ? 1 : 0;
      seen_players += p.vision ? p.vision->players.size() : 0;
      (p.frp.empty() ? no_frp : frp) += 1;
      std::optional<sim::net::Identity> announce;
      if ((c + static_cast<int>(i)) % 7 == 0) announce = sim::net::Identity{static_cast<int>(i) + 1, world.robot_team(ids[i])};
      std::vector<proto::Hear> hears;
      if (c % 4 == 1) hears.push_back({std::nullopt, world.time(), i == 0, 0.3 * static_cast<double>(i), "hello"});
      if (c % 8 == 1) hears.push_back({std::string("Opponent"), world.time(), false, -1.0, "x"});
      const model::RobotType& type = world.robot_model(ids[i]);
      REQUIRE(agents[i].send(p, game, type, announce, hears) == fresh(p, game, type, announce, hears));
    }
  }
  CHECK(sees == 13 * 4);
  CHECK(seen_players > 0);
  CHECK(frp > 0);
  CHECK(no_frp > 0);
}

TEST_CASE("a reused value follows a See that shrinks, loses its ground truth, goes and comes back", "[unit][wire]") {
  const model::RobotType& type = model::nao_models().type(0);
  auto part = [](const char* name, double d) { return sim::physics::SeenObject{name, {d, 0.1 * d, -0.2}}; };
  sim::physics::Perception big;
  big.time = 12.34;
  big.gyro = {0.1, -0.2, 0.3};
  big.acc = {0.0, 0.1, 9.81};
  big.joint_angles.assign(type.joints.size(), 0.25);
  big.frp.push_back({"lf", {0.01, 0.02, -0.01}, {1.0, 2.0, 20.0}});
  big.frp.push_back({"rf", {0.01, 0.02, -0.01}, {1.0, 2.0, 21.0}});
  sim::physics::VisionSense& v = big.vision.emplace();
  v.objects = {part("F1L", 10.0), part("G2R", 12.0), part("B", 1.5)};
  v.players.push_back({sim::physics::Team::right, 11, {part("head", 3.0), part("rlowerarm", 3.1), part("llowerarm", 3.2),
                                                part("rfoot", 3.3), part("lfoot", 3.4)}});
  v.players.push_back({sim::physics::Team::left, 2, {part("head", 4.0), part("lfoot", 4.4)}});
  v.lines.push_back({{1.0, 0.1, -0.1}, {2.0, 0.2, -0.2}});
  v.lines.push_back({{3.0, 0.1, -0.1}, {4.0, 0.2, -0.2}});
  v.my_pos = Eigen::Vector3d(-1.0, 2.0, 0.54);
  v.my_orien = 0.5;
  v.ball_pos = Eigen::Vector3d(0.0, 0.0, 0.042);

  sim::physics::Perception small = big;
  small.time = 12.36;
  small.joint_angles.resize(2);
  small.frp.erase(small.frp.begin());
  small.vision->objects = {part("F2R_long_name_beyond_sso", 20.0)};
  small.vision->players = {{sim::physics::Team::left, 1, {part("rlowerarm", 0.2)}}};
  small.vision->lines.clear();
  small.vision->my_pos.reset();
  small.vision->ball_pos.reset();

  sim::physics::Perception blind = small;
  blind.time = 12.38;
  blind.vision.reset();
  blind.frp.clear();

  // the game state that goes with each: big's in a free kick, the others' in PlayOn
  sim::game::GameState big_game, small_game;
  big_game.play_mode = sim::game::PlayMode::direct_free_kick_left;
  small_game.play_mode = sim::game::PlayMode::play_on;
  auto game_of = [&](const sim::physics::Perception* p) -> const sim::game::GameState& { return p == &big ? big_game : small_game; };

  const std::optional<sim::net::Identity> announce = sim::net::Identity{7, sim::physics::Team::right};
  const std::pair<const sim::physics::Perception*, bool> sequence[] = {
      {&big, true}, {&small, false}, {&blind, false}, {&big, false}, {&blind, true},
      {&small, false}, {&big, false}, {&big, false}, {&blind, false}, {&blind, false}, {&small, true}};
  Reused agent;
  Reused without_spare;
  for (std::size_t k = 0; k < std::size(sequence); ++k) {
    INFO("step " << k);
    const auto& [p, announced] = sequence[k];
    const std::optional<sim::net::Identity> a = announced ? announce : std::nullopt;
    const std::string expected = fresh(*p, game_of(p), type, a);
    CHECK(agent.send(*p, game_of(p), type, a) == expected);
    sim::net::to_message(*p, game_of(p), type, a, kTeams, without_spare.wire);
    CHECK(proto::format_perception(without_spare.wire) == expected);
    CHECK(agent.spare.vision.has_value() == !p->vision.has_value());  // a See's memory waits between two
  }
  // and the fresh path itself, by hand
  const std::string text = fresh(small, small_game, type, std::nullopt);
  CHECK(text ==
        "(time (now 12.36))(GS (sl 0) (sr 0) (t 0.00) (pm PlayOn))(GYR (n torso) (rt 5.73 -11.46 17.19))"
        "(ACC (n torso) (a 0.00 0.10 9.81))(HJ (n hj1) (ax 14.32))(HJ (n hj2) (ax 14.32))"
        "(See (F2R_long_name_beyond_sso (pol 20.00 114.59 -11.46)) (P (team Probe) (id 1) (rlowerarm (pol 0.20 1.15 -11.46)))"
        " (myorien 28.65))(FRP (n rf) (c 0.01 0.02 -0.01) (f 1.00 2.00 21.00))");
}
