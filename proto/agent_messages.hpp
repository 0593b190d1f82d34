// The agent port's messages as typed values, both directions, with parse and format for each.
// Server -> agent: one Perception per cycle (time, GS, GYR, ACC, HJ, FRP, See, hear).
// Agent -> server: a list of Commands (scene, init, beam, hinge effectors, syn, say, pass).
//
// Values are SI: angles in rad, rates in rad/s, distances in m, forces in N. The wire's degrees
// are converted in one place, proto/units.hpp. Unknown predicates are kept as trees and skipped.
//
// Unusable values in a perception (the rule of parse_perception_into): a number that is nan,
// inf (any spelling: nan, -nan, NaN, inf, -inf, infinity...) or out of range, text that is not a
// number where one belongs, a list where an atom belongs, a missing or extra value, a missing
// field or a name outside its set (GS team) drops the smallest thing that holds it and nothing
// else:
//   - in a See, that one item: a flag, goal post or ball, a line, mypos, myorien, ballpos, a
//     player (when its team or id is unusable), or one body part of a player;
//   - elsewhere, that one perceptor item: a time, GS, GYR, ACC, HJ, FRP or hear.
// Each drop is noted in Perception::skipped as an Error naming the field and the offset. Only a
// malformed S-expression (unbalanced parentheses, a control byte, too deep, too long) fails the
// whole message. NOTE: the real rcssserver3d has been seen to write `nan` into one line of a See
// in about one trial of 25; the rest of that message is good.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "proto/result.hpp"
#include "proto/sexp.hpp"

namespace gs::proto {

/// Three components x, y, z.
using Vec3 = std::array<double, 3>;

/// Which side a team plays on.
enum class Side { left, right };

// ---- perceptors (server -> agent) ---------------------------------------------------------------

/// `(GS (unum 1) (team left) (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))`.
struct GameState {
  std::optional<int> unum;  ///< only in the first GS after init
  std::optional<Side> team;  ///< only in the first GS after init
  int score_left = 0;
  int score_right = 0;
  double game_time = 0.0;  ///< s
  std::string play_mode;   ///< e.g. "BeforeKickOff", "PlayOn"
  bool operator==(const GameState&) const = default;
};

/// `(GYR (n torso) (rt X Y Z))`: angular velocity in the torso frame, rad/s (deg/s on the wire).
struct GyroRate {
  std::string name;
  Vec3 rate{};
  bool operator==(const GyroRate&) const = default;
};

/// `(ACC (n torso) (a X Y Z))`: proper acceleration in the torso frame, m/s^2.
struct Accelerometer {
  std::string name;
  Vec3 accel{};
  bool operator==(const Accelerometer&) const = default;
};

/// `(HJ (n llj3) (ax DEG))`: one hinge angle, rad (degrees on the wire).
struct HingeJointState {
  std::string name;
  double angle = 0.0;
  bool operator==(const HingeJointState&) const = default;
};

/// `(FRP (n lf) (c X Y Z) (f FX FY FZ))`: force on a foot and its centre, in the foot's frame.
struct ForceResistance {
  std::string name;
  Vec3 centre{};  ///< m
  Vec3 force{};   ///< N
  bool operator==(const ForceResistance&) const = default;
};

/// `(pol DIST THETA PHI)`: a point seen from the camera; m and rad (degrees on the wire).
struct Polar {
  double distance = 0.0;
  double theta = 0.0;  ///< horizontal angle, rad
  double phi = 0.0;    ///< vertical angle, rad
  bool operator==(const Polar&) const = default;
};

/// A flag, goal post or the ball: `(F1L (pol ...))`, `(G2R (pol ...))`, `(B (pol ...))`; also a
/// player's body part `(head (pol ...))`.
struct SeenObject {
  std::string name;
  Polar pol;
  bool operator==(const SeenObject&) const = default;
};

/// `(P (team T) (id N) (head (pol ...)) (rlowerarm (pol ...)) ...)`.
struct SeenPlayer {
  std::string team;  ///< empty when the P had no (team T) item (the server always writes one)
  std::optional<int> id;
  std::vector<SeenObject> parts;
  bool operator==(const SeenPlayer&) const = default;
};

/// `(L (pol ...) (pol ...))`: a visible stretch of a field line.
struct SeenLine {
  Polar begin;
  Polar end;
  bool operator==(const SeenLine&) const = default;
};

/// `(See ...)`, every third cycle. The server writes objects, players, mypos, myorien, ballpos,
/// lines, in that order; format_perception does the same.
struct Vision {
  std::vector<SeenObject> objects;  ///< flags, goal posts, ball, in the order received
  std::vector<SeenPlayer> players;
  std::optional<Vec3> mypos;        ///< camera position, world frame, m (ground truth, if enabled)
  std::optional<double> myorien;    ///< heading, rad (degrees on the wire)
  std::optional<Vec3> ballpos;      ///< ball position, world frame, m
  std::vector<SeenLine> lines;
  std::vector<SexpTree> unknown;  ///< list items not understood, each as its own tree
  bool operator==(const Vision&) const = default;
};

/// `(hear TIME self MESSAGE)` or `(hear TIME DIRECTION MESSAGE)`; newer servers put the
/// speaker's team name first: `(hear TEAM TIME DIRECTION MESSAGE)`.
struct Hear {
  std::optional<std::string> team;
  double time = 0.0;     ///< s
  bool self = false;     ///< said by this agent
  double direction = 0.0;  ///< rad (degrees on the wire); 0 when self
  std::string message;
  bool operator==(const Hear&) const = default;
};

/// One cycle's perception.
struct Perception {
  std::optional<double> time;  ///< `(time (now T))`, simulation time, s
  std::optional<GameState> game;
  std::vector<Hear> hears;
  std::vector<GyroRate> gyros;
  std::vector<Accelerometer> accels;
  std::vector<HingeJointState> joints;  ///< in the order received
  std::vector<ForceResistance> frps;    ///< feet in contact only
  std::optional<Vision> vision;
  std::vector<SexpTree> unknown;  ///< top-level predicates not understood, each as its own tree
  /// What parsing dropped because a value was unusable (see the rule at the top of this file),
  /// one Error per dropped item, in message order; empty for a good message. Not formatted.
  std::vector<Error> skipped;
  bool operator==(const Perception&) const = default;

  /// The joint named `name` (e.g. "llj3"), or nullptr.
  [[nodiscard]] const HingeJointState* joint(std::string_view name) const;
  /// The FRP named `name` (e.g. "lf"), or nullptr.
  [[nodiscard]] const ForceResistance* frp(std::string_view name) const;
};

/// Parses a server -> agent message into `out`, reusing its memory (for the per-cycle loop: a
/// message like the last one allocates nothing; noting a dropped item may).
/// An item holding an unusable value (nan, inf, not a number, missing) is dropped and noted in
/// out.skipped, e.g. {offset 404, "See.L.pol", "expected a finite number, got 'nan'"}; the rest
/// of the message is kept (the rule at the top of this file).
/// @param text the message without its length prefix.
/// @param scratch a tree reused between calls to avoid allocation.
/// @returns nothing on success (out.skipped may hold drops), else the Error of a malformed
///          S-expression (unbalanced parenthesis, control byte, too deep, too long). `out` is
///          unspecified after an error.
[[nodiscard]] std::optional<Error> parse_perception_into(std::string_view text, Perception& out,
                                                         SexpTree& scratch, const SexpLimits& limits = {});

/// Parses a server -> agent message; see parse_perception_into.
[[nodiscard]] Result<Perception> parse_perception(std::string_view text, const SexpLimits& limits = {});

/// Writes a perception exactly as rcssserver3d does: time, GS, hear, GYR, ACC, then the joints in
/// the value's order with See after hj2 and each FRP before the ankle-roll joint of its foot
/// (lf before llj6, rf before rlj6, lf1/rf1 before llj7/rlj7), numbers as %.2f, then unknown items.
/// An FRP or See with no such joint goes after the last joint; a player's (team T) is left out
/// when its team is empty (as parsed from a P without one). A non-finite value is written as
/// nan or inf, which parse_perception drops (into skipped): the caller keeps its values finite.
/// `skipped` is not written.
[[nodiscard]] std::string format_perception(const Perception& p);
/// Appends the formatted perception to `out` (no allocation when `out` has the capacity).
void format_perception(const Perception& p, std::string& out);

// ---- effectors (agent -> server) ---------------------------------------------------------------

/// `(scene rsg/agent/nao/nao.rsg)` or `(scene rsg/agent/nao/nao_hetero.rsg 4)`.
struct SceneCommand {
  std::string rsg_path;
  std::optional<int> robot_type;
  bool operator==(const SceneCommand&) const = default;
};
/// `(init (unum N)(teamname NAME))`; unum 0 asks for the next free number.
struct InitCommand {
  int unum = 0;
  std::string team_name;
  bool operator==(const InitCommand&) const = default;
};
/// `(beam X Y ANGLE)`: m, m, rad (degrees on the wire; 0 faces +x).
struct BeamCommand {
  double x = 0.0;
  double y = 0.0;
  double angle = 0.0;
  bool operator==(const BeamCommand&) const = default;
};
/// `(lle3 V)`: a hinge effector's target velocity, rad/s (the wire value, unchanged).
struct HingeCommand {
  std::string name;
  double velocity = 0.0;
  bool operator==(const HingeCommand&) const = default;
};
/// `(syn)`: ends the agent's cycle in sync mode.
struct SynCommand {
  bool operator==(const SynCommand&) const = default;
};
/// `(say MESSAGE)`.
struct SayCommand {
  std::string message;
  bool operator==(const SayCommand&) const = default;
};
/// `(pass)`: asks for pass mode.
struct PassCommand {
  bool operator==(const PassCommand&) const = default;
};
/// Any other command, kept as its tree.
struct UnknownCommand {
  SexpTree tree;
  bool operator==(const UnknownCommand&) const = default;
};

using Command = std::variant<SceneCommand, InitCommand, BeamCommand, HingeCommand, SynCommand, SayCommand,
                             PassCommand, UnknownCommand>;

/// Parses an agent -> server message into its commands, in order. A name like `he1`, `lae3`,
/// `rle7` (letters, 'e', digits) with one number is a hinge effector.
/// @returns the commands, or the Error (sexp syntax or a bad field, e.g. "beam.x").
[[nodiscard]] Result<std::vector<Command>> parse_commands(std::string_view text, const SexpLimits& limits = {});

/// Writes commands as an agent sends them: `(init (unum 1)(teamname Probe))(he1 0.5)(syn)`.
/// Velocities use the shortest text that reads back to the same double; beam numbers are
/// written with at most 6 decimals (trailing zeros dropped). Throws std::invalid_argument for a
/// name or message that is empty or holds a parenthesis or whitespace (a caller bug).
[[nodiscard]] std::string format_commands(const std::vector<Command>& commands);
/// Appends one command to `out`; throws like format_commands.
void format_command(const Command& command, std::string& out);

}  // namespace gs::proto
