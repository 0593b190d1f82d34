#include "sim_server/net/perception_message.hpp"

#include <algorithm>
#include <string_view>

namespace gs::sim::net {
namespace {

proto::Vec3 vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

proto::Polar polar(const physics::Polar& p) { return {p.dist, p.theta, p.phi}; }

// NOTE: the names are the same as last cycle's almost always; comparing is cheaper than assign.
void set(std::string& dst, std::string_view src) {
  if (std::string_view(dst) != src) dst.assign(src);
}

// `out` gets the vision `v`, keeping the strings and vectors it already holds
void assign_vision(const physics::VisionSense& v, const std::array<std::string, 2>& team_names, proto::Vision& out) {
  out.objects.resize(v.objects.size());
  for (std::size_t i = 0; i < v.objects.size(); ++i) {
    set(out.objects[i].name, v.objects[i].name);
    out.objects[i].pol = polar(v.objects[i].pos);
  }
  out.players.resize(v.players.size());
  for (std::size_t i = 0; i < v.players.size(); ++i) {
    const physics::SeenPlayer& pl = v.players[i];
    proto::SeenPlayer& sp = out.players[i];
    set(sp.team, team_names[pl.team == physics::Team::left ? 0 : 1]);
    sp.id = pl.unum;
    sp.parts.resize(pl.parts.size());
    for (std::size_t k = 0; k < pl.parts.size(); ++k) {
      set(sp.parts[k].name, pl.parts[k].name);
      sp.parts[k].pol = polar(pl.parts[k].pos);
    }
  }
  out.lines.resize(v.lines.size());
  for (std::size_t i = 0; i < v.lines.size(); ++i) out.lines[i] = {polar(v.lines[i].begin), polar(v.lines[i].end)};
  out.mypos.reset();
  out.myorien.reset();
  out.ballpos.reset();
  if (v.my_pos) out.mypos = vec(*v.my_pos);
  if (v.my_orien) out.myorien = *v.my_orien;
  if (v.ball_pos) out.ballpos = vec(*v.ball_pos);
  out.unknown.clear();
}

}  // namespace

proto::Side to_message(physics::Team team) { return team == physics::Team::left ? proto::Side::left : proto::Side::right; }

void to_message(const physics::Perception& p, const game::GameState& game, const model::RobotType& type,
             const std::optional<Identity>& announce, const std::array<std::string, 2>& team_names,
             proto::Perception& out, PerceptionSpare* spare) {
  out.time = p.time;

  // game state; unum and side only when the server announces them
  proto::GameState& gs = out.game ? *out.game : out.game.emplace();
  gs.score_left = game.score_left;
  gs.score_right = game.score_right;
  gs.game_time = game.game_time;
  set(gs.play_mode, game::play_mode_name(game.play_mode));
  gs.unum.reset();
  gs.team.reset();
  if (announce) {
    gs.unum = announce->unum;
    gs.team = to_message(announce->team);
  }

  out.hears.clear();

  // IMU
  out.gyros.resize(1);
  set(out.gyros[0].name, "torso");
  out.gyros[0].rate = vec(p.gyro);
  out.accels.resize(1);
  set(out.accels[0].name, "torso");
  out.accels[0].accel = vec(p.acc);

  // every hinge, in the model's order (the real server's)
  const std::size_t joints = std::min(type.joints.size(), p.joint_angles.size());
  out.joints.resize(joints);
  for (std::size_t i = 0; i < joints; ++i) {
    set(out.joints[i].name, type.joints[i].perceptor);
    out.joints[i].angle = p.joint_angles[i];
  }

  // feet in contact
  out.frps.resize(p.frp.size());
  for (std::size_t i = 0; i < p.frp.size(); ++i) {
    set(out.frps[i].name, p.frp[i].name);
    out.frps[i].centre = vec(p.frp[i].centre);
    out.frps[i].force = vec(p.frp[i].force);
  }

  // vision, every third cycle; between two, its memory waits in `spare`
  if (p.vision) {
    if (!out.vision) {
      if (spare != nullptr && spare->vision) {
        out.vision = std::move(spare->vision);
        spare->vision.reset();
      } else {
        out.vision.emplace();
      }
    }
    assign_vision(*p.vision, team_names, *out.vision);
  } else if (out.vision) {
    if (spare != nullptr) spare->vision = std::move(out.vision);
    out.vision.reset();
  }

  out.unknown.clear();
}

proto::Perception to_message(const physics::Perception& p, const game::GameState& game, const model::RobotType& type,
                          const std::optional<Identity>& announce, const std::array<std::string, 2>& team_names) {
  proto::Perception out;
  to_message(p, game, type, announce, team_names, out);
  return out;
}

}  // namespace gs::sim::net
