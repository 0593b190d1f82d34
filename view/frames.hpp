// The messages the view sends to a browser over its WebSocket, one JSON object per text frame,
// told apart by "type":
//
//   hello   first, once: {"type":"hello","version":1,"mode":"sim"|"gait"|"compare"|"log","sim":"HOST:PORT","run":DIR|null,
//           "models":{"0":{"torso":{"shape":"box","size":[x,y,z]},"head":{"shape":"sphere",
//           "radius":r},...},...}}: every robot type's body shapes (m, body frame)
//   status  the monitor link: {"type":"status","monitor":"connected"|"connecting"|"lost",
//           "detail":TEXT,"messages":N}
//   scene   a frame of the scene: {"type":"scene","seq":N,"time":T,"play_mode":NAME,
//           "score":[L,R],"teams":[LEFT,RIGHT],"field":{"length":..,"width":..,"goal_width":..,
//           "goal_depth":..,"goal_height":..,"ball_radius":..},"ball":[x,y,z]|null,
//           "robots":[{"side":S,"team":NAME,"unum":N,"type":T,"bodies":[[NAME,x,y,z,qx,qy,qz,qw],..],
//           "particle":{"swarm":S,"client":C,"F":F,"speed":V,"trials":N}|absent},..]}
//   run     the run's progress (with --run): {"type":"run","dir":DIR,"walk":BOOL,"swarms":N,
//           "reset":BOOL,"rows":[[evaluations,gbest,[lbest...],round,seconds],..],"stop":TEXT|null,
//           "best":{"names":[..],"position":[..],"fitness":F,"round":R,"evaluations":E,
//           "speed":V|null,"gait":{..}|null}|null,"particles":[{"log":..,"swarm":..,"client":..,
//           "side":..,"unum":..,"trials":..,"F":..,"speed":..,"fell":..},..]}
//           rows holds only the rounds the browser has not had yet, unless reset is true.
//   own     the view's own simulator and agent (--gait, or --run alone; view/own_sim.hpp):
//           {"type":"own","gait":FILE,"phase":"starting"|"walking"|"restarting"|"waiting"|"stopped",
//           "detail":TEXT,"trial":N,"finished":N,"falls":N,"sim_time":T|null,"trials":[{"trial":N,
//           "F":F,"speed":V,"walked":T,"fell":BOOL},..] (the last 20),"plan":{"trial":N,
//           "steps":[["left"|"right",x,y,yaw,land],..]}}
//   compare the runs side by side (--run more than once; view/run_compare.hpp): {"type":"compare",
//           "runs":[{"dir":DIR,"label":NAME,"walk":BOOL,"rows":[[evaluations,gbest,seconds,round],..],
//           "best":{"fitness":F,"round":R}|null,"config":FILE|WHY,"problem":TEXT|null,"stop":TEXT|null},..],
//           "differences":[{"key":"parameters.Ds.upper","values":[V,..]},..],
//           "at_equal":{"evaluations":{"x":E,"values":[gbest,..]},"seconds":{"x":S,"values":[..]}}}
//   log     with --log, the playback's state: see LogPlayback::frame_json (view/log_player.hpp)
//
// Lengths in m, times in s, speeds in m/s; numbers that are not finite are null.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "common/robot_model.hpp"
#include "view/run_watch.hpp"
#include "view/scene.hpp"

namespace gs::view {

/// What the hello frame says the view is connected to.
struct HelloInfo {
  std::string sim;  ///< the simulator's monitor HOST:PORT
  std::string run;  ///< the run folder, or "" without --run
  std::string mode = "sim";  ///< "sim" (--sim), "gait" (the view's own simulator), "compare" (runs only), "log" (--log)
};

/// The hello frame: the body shapes of every robot type in `models`.
[[nodiscard]] std::string hello_frame(const model::RobotModels& models, const HelloInfo& info);

/// The status frame of the monitor link.
[[nodiscard]] std::string status_frame(const std::string& monitor, const std::string& detail, std::uint64_t messages);

/// Finds the particle that drives a robot (side, unum); may return null.
using ParticleLookup = std::function<const ParticleStatus*(const std::string& side, int unum)>;

/// A scene frame with sequence number `seq`; robots get a "particle" when `lookup` knows them.
/// Poses are written to 0.1 mm and quaternions to 5 decimals.
[[nodiscard]] std::string scene_frame(const SceneView& scene, std::uint64_t seq, const ParticleLookup& lookup = {});

/// A run frame with the rounds from index `rows_from` on (all of them when `reset`).
[[nodiscard]] std::string run_frame(const RunState& run, const std::string& dir, std::size_t rows_from, bool reset);

}  // namespace gs::view
