// `gaitswarm-agent plan`: plans a walk with the walk engine and writes its trajectories as CSV.
#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "agent/cli.hpp"
#include "agent/cli_common.hpp"
#include "agent/walk/walk_engine.hpp"
#include "common/log.hpp"
#include "common/robot_model.hpp"
#include "common/units.hpp"

namespace gs::agent {
namespace {

namespace po = boost::program_options;

using units::deg;

void write_row(std::ostream& out, const walk::WalkTargets& w) {
  out << w.t << ',' << w.com.x() << ',' << w.com.y() << ',' << w.com.z() << ',' << w.zmp_ref.x() << ','
      << w.zmp_ref.y() << ',' << w.zmp.x() << ',' << w.zmp.y() << ',' << w.left.x << ',' << w.left.y << ','
      << w.left.z << ',' << w.right.x << ',' << w.right.y << ',' << w.right.z;
  for (double q : w.joints) out << ',' << q;
  const int support = w.phase == walk::SupportPhase::single_support ? (w.support == walk::Side::left ? 0 : 1) : -1;
  out << ',' << static_cast<int>(w.phase) << ',' << support << ',' << w.step << ',' << (w.reachable && w.within_limits ? 1 : 0)
      << ',' << w.pelvis.x() << ',' << w.pelvis.y() << ',' << w.pelvis.z() << ',' << w.torso_yaw << ',' << w.left.yaw
      << ',' << w.right.yaw << '\n';
}

}  // namespace

int run_plan(const std::vector<std::string>& args) {
  po::options_description opts(
      "usage: gaitswarm-agent plan --gait FILE|table2|constant-height|default --out plan.csv [options]\n\n"
      "Plans a walk from a stand to a stand (start shift, N steps, a closing step, stop shift) with the\n"
      "walk engine (paper §2) and writes the trajectories as CSV: SI units, world frame (x forward at the\n"
      "start, y left, z up, origin between the starting feet), radians. Columns: t, com_x/y/z (pendulum CoM,\n"
      "z above the ground), zmp_ref_x/y, zmp_x/y (ZMP of the solved CoM by Eqs. 3/4), lfoot_x/y/z, rfoot_x/y/z\n"
      "(sole centres), llj1..llj6, rlj1..rlj6, then phase (0 stand, 1 double, 2 single support), support\n"
      "(0 left, 1 right, -1 none), step, ik_ok, pelvis_x/y/z, torso_yaw, lfoot_yaw, rfoot_yaw.\n\noptions");
  opts.add_options()
      ("help,h", "show this help")
      ("gait", po::value<std::string>(), "gait parameters: a preset name or a JSON file {\"a0\": 0.195, ...} (keys override the defaults)")
      ("forward", po::value<double>(), "forward body motion, m per step (|forward| <= Ds; default: the gait's own Ds)")
      ("lateral", po::value<double>()->default_value(0.0), "sideways body motion, m per step, + to the left (|lateral| <= D_lat)")
      ("turn", po::value<double>()->default_value(0.0), "turn, DEGREES per step, + counter-clockwise (|turn| <= S_theta)")
      ("steps", po::value<int>()->default_value(20), "number of steps (a closing step is added)")
      ("dt", po::value<double>()->default_value(0.005, "0.005"), "plan grid step and CSV row spacing, s (0.001-0.02)")
      ("preview-steps", po::value<int>()->default_value(8), "receding window length, steps (>= 4)")
      ("robot-type", po::value<int>()->default_value(0), "rcssserver3d robot type 0-4")
      ("out", po::value<std::string>(), "output CSV file")
      ("log-level", po::value<std::string>()->default_value("info"), "trace, debug, info, warn, error, critical, off");

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(opts).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "gaitswarm-agent plan: " << e.what() << "\n(see gaitswarm-agent plan --help)\n";
    return 1;
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  auto log = gs::log::get("walk");
  walk::GaitParams params;
  walk::StepRequest request;
  walk::WalkOptions options;
  int type = 0, steps = 0;
  try {
    gs::log::set_level(vm["log-level"].as<std::string>());
    if (!vm.count("gait")) throw std::invalid_argument("--gait is required");
    if (!vm.count("out")) throw std::invalid_argument("--out is required");
    params = load_gait(vm["gait"].as<std::string>());
    // the defaults work with any gait: full steps forward (the gait's Ds), straight
    const bool forward_given = vm.count("forward") > 0;
    request = {forward_given ? vm["forward"].as<double>() : params.step_length, vm["lateral"].as<double>(),
               vm["turn"].as<double>() * deg};
    if (!forward_given) log->info("forward {:.4f} m/step (the gait's Ds; --forward to change it)", request.forward);
    steps = vm["steps"].as<int>();
    if (steps < 0 || steps > 10000) throw std::invalid_argument("--steps " + std::to_string(steps) + " is outside [0, 10000]");
    options.plan_dt = vm["dt"].as<double>();
    options.preview_steps = vm["preview-steps"].as<int>();
    type = vm["robot-type"].as<int>();
    if (type < 0 || type >= static_cast<int>(gs::model::nao_models().types.size()))
      throw std::invalid_argument("--robot-type " + std::to_string(type) + " is outside [0, 4]");
    if (!(options.plan_dt >= 0.001 && options.plan_dt <= 0.02))
      throw std::invalid_argument("--dt " + std::to_string(options.plan_dt) + " s is outside [0.001, 0.02]");
    if (options.preview_steps < 4 || options.preview_steps > 50)
      throw std::invalid_argument("--preview-steps " + std::to_string(options.preview_steps) + " is outside [4, 50]");
    // name the flag behind a request the gait cannot do, in the flag's unit
    auto limit = [](const char* flag, double v, double max, const char* unit, const char* param) {
      if (!(std::isfinite(v) && std::abs(v) <= max + 1e-12)) {
        std::ostringstream m;
        m << flag << " " << v << " " << unit << " is outside [" << -max << ", " << max << "] (the gait's " << param << ")";
        throw std::invalid_argument(m.str());
      }
    };
    limit("--forward", request.forward, params.step_length, "m/step", "Ds");
    limit("--lateral", request.lateral, params.lateral_step, "m/step", "D_lat");
    limit("--turn", vm["turn"].as<double>(), params.turn_angle / deg, "deg/step", "S_theta");
  } catch (const std::exception& e) {
    std::cerr << "gaitswarm-agent plan: " << e.what() << "\n";
    return 1;
  }

  try {
    const auto geometry = walk::LegGeometry::from_model(gs::model::nao_models().type(type));
    walk::WalkEngine engine(params, geometry, request, steps, options);
    const auto& f = engine.feasibility();
    if (!f.feasible) log->warn("gait is infeasible for the pendulum (clamped in the solve): {}", f.reason);
    log->info("pendulum offset {:.4f} m (CoM height above ground = c_z + offset), plan {:.3f} s, {} steps",
              engine.pendulum_offset(), engine.end_time(), engine.footsteps().steps.size());
    log->info("model CoM in the standing pose: {:.4f} m ahead of the pelvis point (x_f = {:.4f} m)",
              engine.model_com_offset().x(), params.com_offset);

    std::ofstream out(vm["out"].as<std::string>());
    if (!out) throw std::runtime_error("cannot write --out '" + vm["out"].as<std::string>() + "'");
    out.precision(9);
    out << "t,com_x,com_y,com_z,zmp_ref_x,zmp_ref_y,zmp_x,zmp_y,lfoot_x,lfoot_y,lfoot_z,rfoot_x,rfoot_y,rfoot_z,"
           "llj1,llj2,llj3,llj4,llj5,llj6,rlj1,rlj2,rlj3,rlj4,rlj5,rlj6,"
           "phase,support,step,ik_ok,pelvis_x,pelvis_y,pelvis_z,torso_yaw,lfoot_yaw,rfoot_yaw\n";
    const auto rows = static_cast<long>(std::floor(engine.end_time() / options.plan_dt + 1e-9));
    long bad_ik = 0;
    double worst_zmp = 0.0;
    for (long i = 0; i <= rows; ++i) {
      const auto w = engine.targets_at(static_cast<double>(i) * options.plan_dt);
      if (!(w.reachable && w.within_limits)) ++bad_ik;
      worst_zmp = std::max(worst_zmp, (w.zmp - w.zmp_ref).norm());
      write_row(out, w);
    }
    out.close();
    if (!out) throw std::runtime_error("writing --out '" + vm["out"].as<std::string>() + "' failed");
    if (bad_ik > 0) log->warn("{} of {} rows have leg targets out of reach or out of the joint limits (ik_ok = 0)", bad_ik, rows + 1);
    log->info("wrote {} rows to {}; max |zmp - zmp_ref| = {:.2f} mm", rows + 1, vm["out"].as<std::string>(), 1000.0 * worst_zmp);
    return 0;
  } catch (const std::exception& e) {
    log->error("plan: {}", e.what());
    return 2;
  }
}

}  // namespace gs::agent
