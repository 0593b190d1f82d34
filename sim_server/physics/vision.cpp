// The See perceptor (RestrictedVisionPerceptor with a dynamic sense axis): landmarks, the
// ball, other robots' parts and clipped field lines in polar coordinates from the camera (the
// head body), inside the view cone; optional seeded noise and ground truth.
#include "sim_server/physics/detail/world_impl.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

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

  // a point object: too close or outside the cone gives nothing; the calibration error is an
  // offset in the camera's frame (RestrictedVisionPerceptor adds it after the rotation)
  std::optional<Polar> look(const Eigen::Vector3d& world_pos) {
    const Eigen::Vector3d rel = world_pos - cam_.pos;
    if (rel.norm() <= vp_.min_distance) return std::nullopt;
    const Polar p = polar_of(cam_.rot_t * rel + cam_.error);
    if (!in_cone(p)) return std::nullopt;
    return noisy(p);
  }

  // a line, as the real server clips it (RestrictedVisionPerceptor::SenseLine): a line with both
  // ends in the cone is reported whole; otherwise an end behind the image plane (y = 0.1 m) is
  // moved onto it, the line is projected onto that plane, and where it crosses the image
  // rectangle's edges (taken in the order top, bottom, left, right) are its new ends: two
  // crossings replace both ends, the first as the begin point; one replaces the end that was out
  // of the cone. A line with an end still out of the cone is not seen.
  // NOTE: the end points keep the field line's direction unless two crossings replace them, when
  // the edge order decides; a client that keys on direction sees that, so it is kept.
  std::optional<SeenLine> look_line(const FieldLine& line) {
    Eigen::Vector3d a = cam_.rot_t * (line.begin - cam_.pos) + cam_.error;
    Eigen::Vector3d b = cam_.rot_t * (line.end - cam_.pos) + cam_.error;
    bool see_a = visible(a);
    bool see_b = visible(b);
    if (!(see_a && see_b)) {
      // the part in front of the image plane
      if (a.y() < kFocal && b.y() >= kFocal) a = b + (a - b) * ((kFocal - b.y()) / (a.y() - b.y()));
      else if (b.y() < kFocal && a.y() >= kFocal) b = a + (b - a) * ((kFocal - a.y()) / (b.y() - a.y()));
      if (a.y() > 0.0 && b.y() > 0.0) {
        const std::vector<Eigen::Vector3d> cut = crossings(a, b);
        if (cut.size() == 2) {
          a = cut[0];
          b = cut[1];
          see_a = see_b = true;
        } else if (cut.size() == 1) {
          if (!see_a) {
            a = cut[0];
            see_a = true;
          } else {
            b = cut[0];
            see_b = true;
          }
        }
      }
    }
    if (!(see_a && see_b)) return std::nullopt;
    return SeenLine{noisy(polar_of(a)), noisy(polar_of(b))};
  }

 private:
  static constexpr double kFocal = 0.1;  // the image plane's distance, m (SenseLine's focal length)

  bool in_cone(const Polar& p) const {
    return std::abs(p.theta) <= vp_.h_cone / 2.0 && std::abs(p.phi) <= vp_.v_cone / 2.0;
  }
  // a camera-frame point the perceptor reports: far enough and in the cone
  bool visible(const Eigen::Vector3d& c) const { return c.norm() > vp_.min_distance && in_cone(polar_of(c)); }

  // the points of the camera-frame segment a-b (both in front of the camera) whose projections
  // lie on the image rectangle's edges, at most two, in the edge order top, bottom, left, right
  std::vector<Eigen::Vector3d> crossings(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const Eigen::Vector2d pa(a.x() * kFocal / a.y(), a.z() * kFocal / a.y());
    const Eigen::Vector2d pb(b.x() * kFocal / b.y(), b.z() * kFocal / b.y());
    const double u = std::tan(vp_.h_cone / 2.0) * kFocal;
    const double v = std::tan(vp_.v_cone / 2.0) * kFocal;
    // each edge: the image coordinate it fixes (0: u, 1: v), its value, the other's half range
    const std::array<std::array<double, 3>, 4> edges = {{{1.0, v, u}, {1.0, -v, u}, {0.0, -u, v}, {0.0, u, v}}};
    std::vector<Eigen::Vector3d> out;
    for (const auto& [axis_d, at, half] : edges) {
      const int k = static_cast<int>(axis_d);
      const double d = pb[k] - pa[k];
      if (std::abs(d) < 1e-12) continue;  // parallel to the edge
      const double s = (at - pa[k]) / d;
      if (s < 0.0 || s > 1.0) continue;
      const Eigen::Vector2d ip = pa + s * (pb - pa);
      if (std::abs(ip[1 - k]) > half) continue;
      out.push_back(on_segment(a, b, ip));
      if (out.size() == 2) break;
    }
    return out;
  }

  // the point of segment a-b that projects onto image point ip (x = u y / f, z = v y / f)
  static Eigen::Vector3d on_segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector2d& ip) {
    const Eigen::Vector3d d = b - a;
    const double den_u = kFocal * d.x() - ip[0] * d.y();
    const double den_v = kFocal * d.z() - ip[1] * d.y();
    const double t = std::abs(den_u) >= std::abs(den_v) ? (ip[0] * a.y() - kFocal * a.x()) / den_u
                                                        : (ip[1] * a.y() - kFocal * a.z()) / den_v;
    return a + std::clamp(t, 0.0, 1.0) * d;
  }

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
