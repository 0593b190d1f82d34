// The See perceptor (RestrictedVisionPerceptor with a dynamic sense axis): landmarks, the
// ball, other robots' parts and clipped field lines in polar coordinates from the camera (the
// head body), inside the view cone; optional seeded noise and ground truth.
#include "sim_server/physics/detail/world_impl.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace gs::sim::detail {
namespace {

constexpr double pi = std::numbers::pi;

double normalize(double a) {
  while (a > pi) a -= 2.0 * pi;
  while (a < -pi) a += 2.0 * pi;
  return a;
}

// polar coordinates of a camera-frame point (model axes: forward = +y)
Polar polar_of(const Eigen::Vector3d& l) {
  Polar p;
  p.dist = l.norm();
  p.theta = normalize(std::atan2(l.y(), l.x()) - pi / 2.0);
  p.phi = std::atan2(l.z(), std::hypot(l.x(), l.y()));
  return p;
}

struct Camera {
  Eigen::Vector3d pos;
  Eigen::Matrix3d rot_t;   // world to camera
  Eigen::Vector3d error;   // calibration error (zero without noise)
};

class Viewer {
 public:
  Viewer(WorldImpl& w, const Camera& cam) : w_(w), cam_(cam), vp_(w.model->vision) {}

  // a point object: too close or outside the cone gives nothing
  std::optional<Polar> look(const Eigen::Vector3d& world_pos) {
    const Eigen::Vector3d rel = world_pos - cam_.pos + cam_.error;
    if (rel.norm() <= vp_.min_distance) return std::nullopt;
    Polar p = polar_of(cam_.rot_t * rel);
    if (std::abs(p.theta) > vp_.h_cone / 2.0 || std::abs(p.phi) > vp_.v_cone / 2.0) return std::nullopt;
    return noisy(p);
  }

  // a line: clipped to the view frustum (camera looks along +y)
  std::optional<SeenLine> look_line(const FieldLine& line) {
    const Eigen::Vector3d a = cam_.rot_t * (line.begin - cam_.pos + cam_.error);
    const Eigen::Vector3d b = cam_.rot_t * (line.end - cam_.pos + cam_.error);
    const double th = std::tan(vp_.h_cone / 2.0);
    const double tv = std::tan(vp_.v_cone / 2.0);
    // half-spaces n.p >= 0 of the four frustum sides
    const std::array<Eigen::Vector3d, 4> normals = {Eigen::Vector3d(-1.0, th, 0.0), Eigen::Vector3d(1.0, th, 0.0),
                                                    Eigen::Vector3d(0.0, tv, -1.0), Eigen::Vector3d(0.0, tv, 1.0)};
    double t0 = 0.0;
    double t1 = 1.0;
    for (const Eigen::Vector3d& n : normals) {
      const double da = n.dot(a);
      const double db = n.dot(b);
      if (da < 0.0 && db < 0.0) return std::nullopt;
      if (da < 0.0) t0 = std::max(t0, da / (da - db));
      else if (db < 0.0) t1 = std::min(t1, da / (da - db));
    }
    if (t0 >= t1) return std::nullopt;
    const Eigen::Vector3d pa = a + t0 * (b - a);
    const Eigen::Vector3d pb = a + t1 * (b - a);
    if (pa.norm() <= vp_.min_distance || pb.norm() <= vp_.min_distance) return std::nullopt;
    return SeenLine{noisy(polar_of(pa)), noisy(polar_of(pb))};
  }

 private:
  Polar noisy(Polar p) {
    if (!w_.options.vision_noise) return p;
    std::normal_distribution<double> d(0.0, vp_.sigma_dist_percent);
    std::normal_distribution<double> t(0.0, vp_.sigma_theta);
    std::normal_distribution<double> f(0.0, vp_.sigma_phi);
    p.dist += d(w_.rng) * p.dist / 100.0;
    p.theta += t(w_.rng);
    p.phi += f(w_.rng);
    return p;
  }

  WorldImpl& w_;
  Camera cam_;
  const VisionParams& vp_;
};

Eigen::Vector3d flip(const Eigen::Vector3d& p, Team t) {
  return t == Team::right ? Eigen::Vector3d(-p.x(), -p.y(), p.z()) : p;
}

}  // namespace

VisionSense see(WorldImpl& w, Robot& r) {
  VisionSense v;
  const int head = r.model->body_index("head");
  dBodyID hb = r.bodies[static_cast<std::size_t>(head)];
  Camera cam{vec_of(dBodyGetPosition(hb)), rot_of(hb).transpose(),
             w.options.vision_noise ? r.calibration_error : Eigen::Vector3d::Zero()};
  Viewer viewer(w, cam);

  // landmarks and the ball
  for (const Landmark& l : w.model->field.landmarks)
    if (auto p = viewer.look(l.pos)) v.objects.push_back({l.name, *p});
  const Eigen::Vector3d ball = vec_of(dBodyGetPosition(w.ball_body));
  if (auto p = viewer.look(ball)) v.objects.push_back({"B", *p});

  // robots' parts, its own too (its lower arms and feet when they are in the cone; its head is
  // the camera, closer than the nearest thing seen), as the real server lists them
  static const std::array<const char*, 5> parts = {"head", "rlowerarm", "llowerarm", "rfoot", "lfoot"};
  for (auto& [oid, other] : w.robots) {
    if (other.unum == 0) continue;  // no team and number before its init
    SeenPlayer sp{other.team, other.unum, {}};
    for (const char* part : parts) {
      const int b = other.model->body_index(part);
      if (b < 0) continue;
      if (auto p = viewer.look(vec_of(dBodyGetPosition(other.bodies[static_cast<std::size_t>(b)]))))
        sp.parts.push_back({part, *p});
    }
    if (!sp.parts.empty()) v.players.push_back(std::move(sp));
  }

  // field lines
  for (const FieldLine& l : w.model->field.lines)
    if (auto s = viewer.look_line(l)) v.lines.push_back(*s);

  // ground truth, in the team's own view: the camera's position and heading (so the heading
  // turns with the head yaw hj1, as on the real server), the ball
  if (w.options.ground_truth) {
    v.my_pos = flip(cam.pos, r.team);
    const Eigen::Vector3d fwd = rot_of(hb) * Eigen::Vector3d::UnitY();
    double h = std::atan2(fwd.y(), fwd.x());
    if (r.team == Team::right) h = normalize(h + pi);
    v.my_orien = h;
  }
  if (w.options.ground_truth_ball) v.ball_pos = flip(ball, r.team);
  return v;
}

}  // namespace gs::sim::detail
