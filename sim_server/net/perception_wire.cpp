#include "sim_server/net/perception_wire.hpp"

namespace gs::simnet {
namespace {

proto::Vec3 vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

proto::Polar polar(const sim::Polar& p) { return {p.dist, p.theta, p.phi}; }

}  // namespace

proto::Side to_wire(sim::Team team) { return team == sim::Team::left ? proto::Side::left : proto::Side::right; }

proto::Perception to_wire(const sim::Perception& p, const model::RobotType& type,
                          const std::optional<Identity>& announce, const std::array<std::string, 2>& team_names) {
  proto::Perception out;
  out.time = p.time;

  // game state; unum and side only when the server announces them
  proto::GameState gs;
  gs.score_left = p.game.score_left;
  gs.score_right = p.game.score_right;
  gs.game_time = p.game.game_time;
  gs.play_mode = std::string(sim::play_mode_name(p.game.play_mode));
  if (announce) {
    gs.unum = announce->unum;
    gs.team = to_wire(announce->team);
  }
  out.game = std::move(gs);

  // IMU
  out.gyros.push_back({"torso", vec(p.gyro)});
  out.accels.push_back({"torso", vec(p.acc)});

  // every hinge, in the model's order (the real server's)
  out.joints.reserve(type.joints.size());
  for (std::size_t i = 0; i < type.joints.size() && i < p.joint_angles.size(); ++i)
    out.joints.push_back({type.joints[i].perceptor, p.joint_angles[i]});

  // feet in contact
  for (const auto& f : p.frp) out.frps.push_back({f.name, vec(f.centre), vec(f.force)});

  // vision, every third cycle
  if (p.vision) {
    proto::Vision v;
    for (const auto& o : p.vision->objects) v.objects.push_back({o.name, polar(o.pos)});
    for (const auto& pl : p.vision->players) {
      proto::SeenPlayer sp;
      sp.team = team_names[pl.team == sim::Team::left ? 0 : 1];
      sp.id = pl.unum;
      for (const auto& part : pl.parts) sp.parts.push_back({part.name, polar(part.pos)});
      v.players.push_back(std::move(sp));
    }
    for (const auto& l : p.vision->lines) v.lines.push_back({polar(l.begin), polar(l.end)});
    if (p.vision->my_pos) v.mypos = vec(*p.vision->my_pos);
    if (p.vision->my_orien) v.myorien = *p.vision->my_orien;
    if (p.vision->ball_pos) v.ballpos = vec(*p.vision->ball_pos);
    out.vision = std::move(v);
  }
  return out;
}

}  // namespace gs::simnet
