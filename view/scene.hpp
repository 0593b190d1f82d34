// The training scene as a viewer draws it, kept up to date from a simulator's monitor stream
// (proto/monitor_messages.hpp): the field's size from the environment header, the ball, and each
// robot's bodies posed from the scene graph, with the robot's side and number.
//
// Pure: messages in, values out; no sockets. Positions in m, world frame (+x towards the right
// team's goal, +z up); orientations as unit quaternions (x, y, z, w).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proto/monitor_messages.hpp"

namespace gs::view {

/// One body of a robot: the model's body name ("torso", "head", "lthigh", ...) and its pose.
struct BodyPose {
  std::string name;
  std::array<double, 3> pos{};   ///< body centre, m, world frame
  std::array<double, 4> quat{0.0, 0.0, 0.0, 1.0};  ///< body frame -> world, (x, y, z, w)
  bool operator==(const BodyPose&) const = default;
};

/// One robot of the scene.
struct RobotView {
  std::string side;  ///< "left", "right", or "" while the server has not assigned one
  std::string team;  ///< the side's team name from the header, or ""
  int unum = 0;      ///< uniform number; 0 while unknown
  int type = 0;      ///< robot type 0-4, from the torso's mesh naobody<T>
  std::vector<BodyPose> bodies;  ///< torso first, then in scene-graph order
  bool operator==(const RobotView&) const = default;
};

/// The field's measures from the environment header (rcssserver3d's defaults until it says).
struct FieldView {
  double length = 30.0;      ///< m, along x
  double width = 20.0;       ///< m, along y
  double goal_width = 2.1;   ///< m
  double goal_depth = 0.6;   ///< m
  double goal_height = 0.8;  ///< m
  double ball_radius = 0.042;  ///< m
  bool operator==(const FieldView&) const = default;
};

/// Everything a viewer draws at one instant.
struct SceneView {
  FieldView field;
  double time = 0.0;       ///< game time, s
  std::string play_mode;   ///< e.g. "BeforeKickOff"; "" when unknown
  int score_left = 0;
  int score_right = 0;
  std::string team_left;   ///< "" when nobody has joined that side
  std::string team_right;
  std::optional<std::array<double, 3>> ball;  ///< centre, m
  std::vector<RobotView> robots;
  bool operator==(const SceneView&) const = default;
};

/// What feeding one message did.
enum class FeedResult {
  applied,          ///< the scene changed accordingly
  need_full_state,  ///< an update without (or not fitting) a full graph: ask for (reqfullstate)
  no_scene,         ///< a header only; nothing to draw changed but the header fields
};

/// Folds monitor messages into a SceneView: full states (RSG) replace the graph, updates (RDS)
/// change its transforms.
class SceneTracker {
 public:
  /// Applies one message. An update that comes before any full state or does not fit the graph
  /// (a robot joined: the shape changed) leaves the graph as it was and answers need_full_state;
  /// last_error() then says why.
  FeedResult feed(const proto::MonitorMessage& message);

  /// Forgets everything (a new connection starts with a full state).
  void reset();

  /// Whether a full state has been seen since the last reset.
  [[nodiscard]] bool has_graph() const { return graph_.has_value(); }

  /// The scene as of the last message. Rebuilt from the graph when something changed since the
  /// last call, so calling it less often than messages arrive costs less.
  [[nodiscard]] const SceneView& view();

  /// Counts messages applied since the last reset (full states and updates).
  [[nodiscard]] std::uint64_t messages() const { return messages_; }

  /// Why the last need_full_state was answered.
  [[nodiscard]] const std::string& last_error() const { return last_error_; }

  /// Whether every update since the last reset carried every transform of the graph (as
  /// gaitswarm-sim's do; rcssserver3d's carry only what changed). Then an update makes all
  /// earlier ones moot, and a reader that falls behind may apply only the newest.
  [[nodiscard]] bool updates_complete() const { return updates_seen_ > 0 && updates_complete_; }

 private:
  void apply_header(const proto::EnvironmentHeader& h);

  std::optional<proto::SceneGraph> graph_;
  std::vector<std::string> play_modes_;
  SceneView view_;
  bool dirty_ = true;
  std::uint64_t messages_ = 0;
  std::string last_error_;
  std::size_t graph_transforms_ = 0;  // TRF nodes with a transform in the full graph
  std::uint64_t updates_seen_ = 0;
  bool updates_complete_ = true;
};

/// The robots and the ball of a full scene graph, without the header's names and field (those
/// come from SceneTracker). Meshes are grouped into robots as rcssserver3d and gaitswarm-sim
/// write them (see scene.cpp); meshes that are neither a NAO body nor the ball are skipped.
[[nodiscard]] SceneView scene_of(const proto::SceneGraph& graph);

/// The model body a NAO mesh stands for: "models/naobody0.obj" -> "torso", "models/naohead.obj"
/// -> "head", "models/lshank0.obj" -> "lshank", "models/rfoot.obj" -> "rfoot"; "" for any other
/// mesh. `type` (when not null) receives T of naobody<T>.
[[nodiscard]] std::string body_of_mesh(std::string_view mesh, int* type = nullptr);

/// The unit quaternion (x, y, z, w) of the rotation part of `t` (column-major, as on the wire),
/// normalised, so that the wire's rounding of the matrix (%g) does not matter.
[[nodiscard]] std::array<double, 4> quaternion_of(const proto::Transform& t);

}  // namespace gs::view
