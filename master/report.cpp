#include "master/report.hpp"

#include "common/formats.hpp"

#include <cmath>
#include <limits>
#include <spdlog/fmt/fmt.h>

namespace gs::master {

nlohmann::json reported(double core, const cluster::Sense& sense) {
  return std::isfinite(core) ? nlohmann::json(sense.report(core)) : nlohmann::json(nullptr);
}

double core_of(const nlohmann::json& value, const cluster::Sense& sense) {
  return value.is_number() ? sense.report(value.get<double>()) : std::numeric_limits<double>::infinity();
}

void name_sense(nlohmann::json& record, const cluster::Sense& sense) {
  record["quantity"] = sense.quantity;
  record["sense"] = std::string(sense.word());
}

nlohmann::json history_line(const RoundRecord& r, const cluster::Sense& sense, bool walk) {
  using nlohmann::json;
  json h;
  formats::stamp(h, formats::Kind::history);
  h["round"] = r.round;
  h["iteration"] = r.iteration;
  name_sense(h, sense);
  h["evaluations"] = r.evaluations;
  h["out_of_range"] = r.out_of_range;
  h["positions"] = r.evaluations + r.out_of_range;
  h["failed"] = r.failed;
  h["failed_total"] = r.failed_total;
  h["gbest_fitness"] = reported(r.best.fitness, sense);
  if (walk) h["gbest_F"] = h["gbest_fitness"];
  h["gbest_position"] = r.best.position;
  if (!r.best_measures.empty()) h["gbest_measures"] = r.best_measures;
  if (walk) {
    const auto speed = speed_of(r.best_measures);
    h["gbest_speed"] = speed ? json(*speed) : json(nullptr);
  }
  h["gbest_change"] = std::isfinite(r.previous_best) ? json(r.previous_best - r.best.fitness) : json(nullptr);
  // per swarm, null where no lBest came
  json fitness = json::array(), position = json::array(), wait = json::array(), spent = json::array();
  json reporting = json::array();
  for (std::size_t s = 0; s < r.lbests.size(); ++s) {
    const proto::LBest* l = r.lbests[s];
    fitness.push_back(l ? reported(l->fitness, sense) : json(nullptr));
    position.push_back(l ? json(l->position) : json(nullptr));
    wait.push_back(l ? json(l->wait_seconds) : json(nullptr));
    spent.push_back(l ? json(l->fitness_seconds) : json(nullptr));
    if (l) reporting.push_back(static_cast<int>(s));
  }
  h["lbest_fitness"] = fitness;
  h["lbest_position"] = position;
  h["swap_wait_seconds"] = wait;
  h["swap_fitness_seconds"] = spent;
  h["swarms_reporting"] = reporting;
  h["seconds"] = r.seconds;
  h["round_seconds"] = r.round_seconds;
  h["master_wait_seconds"] = r.wait_seconds;
  h["master_work_seconds"] = r.work_seconds;
  h["rate_per_minute"] = r.rate_per_minute;
  h["wall_time"] = r.wall_time;
  h["stop"] = r.stop ? json(*r.stop) : json(nullptr);
  return h;
}

std::optional<double> speed_of(const proto::Measures& measures) {
  const auto it = measures.find("speed");
  if (it == measures.end()) return std::nullopt;
  return it->second;
}

std::string speed_text(const proto::Measures& measures) {
  const auto speed = speed_of(measures);
  return speed ? fmt::format(" ({:.3f} m/s)", *speed) : std::string();
}

proto::Measures measures_at(const std::vector<const proto::LBest*>& lbests, const std::vector<double>& position) {
  for (const proto::LBest* l : lbests)
    if (l != nullptr && !l->measures.empty() && l->position == position) return l->measures;
  return {};
}

double rate_per_minute(std::int64_t evaluations, double period_s) {
  return period_s > 0.0 ? 60.0 * static_cast<double>(evaluations) / period_s : 0.0;
}

std::string evaluations_text(std::int64_t evaluations, std::int64_t out_of_range) {
  if (out_of_range == 0) return fmt::format("{} evaluations", evaluations);
  return fmt::format("{} evaluations of {} positions ({} out of the search range, not evaluated, as in CLPSO)",
                     evaluations, evaluations + out_of_range, out_of_range);
}

std::string change_text(double previous_core, double best_core) {
  if (!std::isfinite(previous_core)) return "first report";
  if (!(best_core < previous_core)) return "no improvement";
  return fmt::format("improved by {:.3g}", previous_core - best_core);
}

std::string iterations_text(std::int64_t first, std::int64_t last, std::int64_t max_iterations) {
  std::string text = first == last ? fmt::format("iteration {}", last) : fmt::format("iterations {}-{}", first, last);
  if (max_iterations > 0) text += fmt::format(" of {}", max_iterations);
  return text;
}

}  // namespace gs::master
