#include "master/report.hpp"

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
