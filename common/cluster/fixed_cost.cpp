#include "common/cluster/fixed_cost.hpp"

#include <charconv>
#include <stdexcept>

namespace gs::cluster {

namespace {

constexpr std::string_view kPrefix = "sleep:";

[[noreturn]] void bad(std::string_view objective, const std::string& what) {
  throw std::invalid_argument("objective '" + std::string(objective) + "': " + what +
                              " (expected sleep:COST[:BENCHMARK], COST like 50ms, 0.2s or 500us)");
}

}  // namespace

std::optional<FixedCost> parse_fixed_cost(std::string_view objective) {
  if (!objective.starts_with(kPrefix)) return std::nullopt;
  std::string_view rest = objective.substr(kPrefix.size());
  FixedCost out;
  if (const auto colon = rest.find(':'); colon != std::string_view::npos) {
    out.benchmark = std::string(rest.substr(colon + 1));
    rest = rest.substr(0, colon);
    if (out.benchmark.empty()) bad(objective, "empty benchmark name after the cost");
  }
  // the number, then its unit
  double value = 0.0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
  if (ec != std::errc() || end == rest.data()) bad(objective, "the cost is not a number");
  const std::string_view unit(end, static_cast<std::size_t>(rest.data() + rest.size() - end));
  double micros = 0.0;
  if (unit == "us") micros = value;
  else if (unit == "ms") micros = value * 1e3;
  else if (unit == "s") micros = value * 1e6;
  else bad(objective, unit.empty() ? "the cost has no unit" : "unknown unit '" + std::string(unit) + "'");
  if (!(micros >= 0.0)) bad(objective, "the cost is negative");
  if (micros > 3600e6) bad(objective, "the cost is over one hour");
  out.cost = std::chrono::microseconds(static_cast<std::int64_t>(micros + 0.5));
  return out;
}

std::string benchmark_of(std::string_view objective) {
  if (auto f = parse_fixed_cost(objective)) return f->benchmark;
  return std::string(objective);
}

}  // namespace gs::cluster
