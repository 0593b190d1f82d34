#include "agent/cli_publish.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

namespace gs::agent {

std::string plan_line(int trial, const walk::FootstepPlan& plan, const Eigen::Vector2d& start, double heading,
                      double sim_time0) {
  const double c = std::cos(heading), s = std::sin(heading);
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& st : plan.steps) {
    // the landing pose, rotated by the start heading and moved to the start
    const double x = start.x() + c * st.to.x - s * st.to.y;
    const double y = start.y() + s * st.to.x + c * st.to.y;
    steps.push_back({{"foot", st.swing == walk::Side::left ? "left" : "right"},
                     {"x", x},
                     {"y", y},
                     {"yaw", std::remainder(heading + st.to.theta, 2.0 * M_PI)},
                     {"land", sim_time0 + st.land}});
  }
  return nlohmann::json{{"type", "plan"}, {"trial", trial}, {"sim_time", sim_time0}, {"steps", std::move(steps)}}.dump();
}

Publisher::Publisher(const std::string& path, double pace) : out_(path, std::ios::app), pace_(pace) {
  if (!out_) throw std::runtime_error("--publish: cannot write " + path);
  if (!(pace >= 0.0 && pace <= 100.0)) throw std::invalid_argument("--pace " + std::to_string(pace) + " must be in 0..100");
}

void Publisher::write(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
}

void Publisher::plan(const walk::FootstepPlan& plan, const Eigen::Vector2d& start, double heading, double sim_time) {
  write(plan_line(trial_, plan, start, heading, sim_time));
}

void Publisher::cycle(double sim_time, double walk_time, int step) {
  if (cycles_++ % 5 == 0) {
    write(nlohmann::json{{"type", "tick"}, {"trial", trial_}, {"sim_time", sim_time}, {"walk_time", walk_time},
                         {"step", step}}
              .dump());
  }
  if (pace_ <= 0.0) return;
  // the walk's clock against the wall's since the walk began, R times faster
  const auto now = std::chrono::steady_clock::now();
  if (!paced_from_) {
    paced_from_ = now;
    paced_walk0_ = walk_time;
  }
  const auto due = *paced_from_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>((walk_time - paced_walk0_) / pace_));
  if (due > now) std::this_thread::sleep_until(due);
}

}  // namespace gs::agent
