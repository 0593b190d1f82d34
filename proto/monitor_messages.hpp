// The monitor port's messages as typed values, with parse and format for each.
// Monitor -> server: trainer commands, `(agent (unum 1) (team Left) (move X Y Z ROT))`,
// `(ball (pos X Y Z))`, `(playMode PlayOn)`, ...
// Server -> monitor: each cycle an environment header, then the scene graph, whole
// `(RSG 0 1)((nd TRF (SLT m00 ... m33) ...) ...)` or only what changed `(RDS 0 1)(...)`.
//
// Values are SI (m, rad, s); the wire's degrees (ROT of move) are converted in proto/units.hpp.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "proto/agent_messages.hpp"
#include "proto/result.hpp"
#include "proto/sexp.hpp"

namespace gs::proto {

// ---- trainer commands (monitor -> server) -------------------------------------------------------

/// The torso pose of `(move X Y Z ROT)`: position in m, world frame; yaw in rad (degrees on the
/// wire; 0 faces world +y, -90 degrees faces +x).
struct AgentMove {
  Vec3 pos{};
  double yaw = 0.0;
  bool operator==(const AgentMove&) const = default;
};
/// gaitswarm-sim's own `(reset X Y ROT)`: the robot back standing at (X, Y) on the ground, all
/// joints at zero angle and velocity, turned to ROT (rad; degrees on the wire; the monitor's
/// convention: 0 faces +y, -90 degrees faces +x). The real rcssserver3d does not know it.
struct AgentReset {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  bool operator==(const AgentReset&) const = default;
};
/// `(agent (unum N) (team Left) (move X Y Z ROT))` and/or `(pos X Y Z)` (position only), or
/// our `(reset X Y ROT)`.
struct AgentCommand {
  int unum = 0;
  Side team = Side::left;  ///< `Left` or `Right` on the wire
  std::optional<AgentMove> move;
  std::optional<Vec3> pos;
  std::optional<AgentReset> reset;
  bool operator==(const AgentCommand&) const = default;
};
/// `(ball (pos X Y Z))`, `(ball (vel X Y Z))` or both: m and m/s, world frame.
struct BallCommand {
  std::optional<Vec3> pos;
  std::optional<Vec3> vel;
  bool operator==(const BallCommand&) const = default;
};
/// `(playMode NAME)`, e.g. PlayOn, BeforeKickOff.
struct PlayModeCommand {
  std::string mode;
  bool operator==(const PlayModeCommand&) const = default;
};
/// `(kickOff Left|Right)`.
struct KickOffCommand {
  Side team = Side::left;  ///< `Left` or `Right` on the wire
  bool operator==(const KickOffCommand&) const = default;
};
/// `(dropBall)`.
struct DropBallCommand {
  bool operator==(const DropBallCommand&) const = default;
};
/// `(killsim)`: the server exits.
struct KillSimCommand {
  bool operator==(const KillSimCommand&) const = default;
};
/// `(reqfullstate)`: the next monitor message carries the whole scene graph.
struct ReqFullStateCommand {
  bool operator==(const ReqFullStateCommand&) const = default;
};
/// `(time T)`: sets the game time, s.
struct SetTimeCommand {
  double time = 0.0;
  bool operator==(const SetTimeCommand&) const = default;
};
/// `(score (left L)(right R))`.
struct ScoreCommand {
  int left = 0;
  int right = 0;
  bool operator==(const ScoreCommand&) const = default;
};
/// Any other command (`select`, `repos`, `getAck`, ...), kept as its tree.
struct UnknownTrainerCommand {
  SexpTree tree;
  bool operator==(const UnknownTrainerCommand&) const = default;
};

using TrainerCommand = std::variant<AgentCommand, BallCommand, PlayModeCommand, KickOffCommand, DropBallCommand,
                                    KillSimCommand, ReqFullStateCommand, SetTimeCommand, ScoreCommand,
                                    UnknownTrainerCommand>;

/// Parses a monitor -> server message into its commands, in order.
/// @returns the commands, or the Error (sexp syntax or a bad field such as "agent.move").
[[nodiscard]] Result<std::vector<TrainerCommand>> parse_trainer_commands(std::string_view text,
                                                                         const SexpLimits& limits = {});
/// Writes commands as the monitor port accepts them, e.g. `(agent (unum 1) (team Left) (move -5 0 0.4 0))`;
/// numbers with at most 6 decimals. Throws std::invalid_argument for a play mode that is not an atom.
[[nodiscard]] std::string format_trainer_commands(const std::vector<TrainerCommand>& commands);
/// Appends one command to `out`; throws like format_trainer_commands.
void format_trainer_command(const TrainerCommand& command, std::string& out);

// ---- state stream (server -> monitor) ----------------------------------------------------------

/// The environment header that starts every monitor message. The first message (and any full
/// state) carries every field; later ones only time and what changed, e.g. `((time 0.04)(play_mode 3))`.
struct EnvironmentHeader {
  std::vector<std::pair<std::string, double>> settings;  ///< FieldLength ... PassModeDuration, in order
  std::vector<std::string> play_modes;  ///< index -> name, for play_mode
  std::optional<std::string> team_left;
  std::optional<std::string> team_right;
  std::optional<double> time;  ///< game time, s
  std::optional<int> half;
  std::optional<int> score_left;
  std::optional<int> score_right;
  std::optional<int> play_mode;  ///< index into play_modes
  std::vector<SexpTree> unknown;  ///< items not understood, each as its own tree
  bool operator==(const EnvironmentHeader&) const = default;

  /// The value of setting `name` (e.g. "FieldLength", in its wire unit, m or s), if present.
  [[nodiscard]] std::optional<double> setting(std::string_view name) const;
};

/// A 4x4 homogeneous transform, column-major as on the wire (SLT m00 m10 m20 m30 m01 ...):
/// element (row r, column c) is m[4c + r]; the translation is m[12], m[13], m[14].
using Transform = std::array<double, 16>;

/// A property of a scene node, e.g. `(load models/naobody0.obj)`, `(sSc 0.1 0.1 0.1)`; args as text.
struct SceneProperty {
  std::string name;
  std::vector<std::string> args;
  bool operator==(const SceneProperty&) const = default;
};

/// One `(nd ...)` node: a transform (TRF, with SLT), a mesh (StaticMesh, SMN), a light, ...
struct SceneNode {
  std::string kind;  ///< "TRF", "StaticMesh", "SMN", "Light"; empty in RDS updates, which omit it
  std::optional<Transform> transform;  ///< the SLT, when present
  std::vector<SceneProperty> props;
  std::vector<SceneNode> children;
  bool operator==(const SceneNode&) const = default;

  /// The path of `(load PATH ...)` (e.g. "models/soccerball.obj"), or "" when there is none.
  [[nodiscard]] std::string_view mesh() const;
};

/// The scene graph part of a monitor message.
struct SceneGraph {
  bool full = true;  ///< RSG (whole graph) or RDS (update: same shape, only changed data)
  int version_major = 0;
  int version_minor = 1;
  std::vector<SceneNode> nodes;  ///< the top-level nodes
  bool operator==(const SceneGraph&) const = default;
};

/// One server -> monitor message.
struct MonitorMessage {
  EnvironmentHeader header;
  std::optional<SceneGraph> scene;
  bool operator==(const MonitorMessage&) const = default;
};

/// Parses a server -> monitor message (header, then optionally RSG/RDS and the node list).
/// @returns the message, or the Error (sexp syntax, a bad header field, an SLT without 16 numbers).
[[nodiscard]] Result<MonitorMessage> parse_monitor_message(std::string_view text, const SexpLimits& limits = {});

/// Writes a monitor message with rcssserver3d's spacing: header items back to back, numbers as
/// %g, `(nd TRF (SLT ...)(nd ...))`, properties after a space except resetMaterials.
/// Throws std::invalid_argument for a name that is not an atom.
[[nodiscard]] std::string format_monitor_message(const MonitorMessage& message);

/// The product a*b of two column-major transforms (apply b, then a).
[[nodiscard]] Transform multiply(const Transform& a, const Transform& b);

/// A mesh and its pose in the world.
struct MeshPose {
  std::string mesh;   ///< the loaded path, e.g. "models/naobody0.obj"
  Transform world{};  ///< product of the transforms from the root down to the mesh
};

/// Every mesh of a full scene graph with its world transform, in graph order. The ball is the mesh
/// "models/soccerball.obj"; a NAO's torso is "models/naobody<T>.obj".
[[nodiscard]] std::vector<MeshPose> mesh_poses(const SceneGraph& graph);

/// Applies an RDS update to a full graph: every transform the update carries replaces the one at
/// the same place. @returns an Error naming the node path where the shapes differ (a new robot
/// needs a full state; ask with ReqFullStateCommand).
[[nodiscard]] std::optional<Error> apply_scene_update(SceneGraph& graph, const SceneGraph& update);

}  // namespace gs::proto
