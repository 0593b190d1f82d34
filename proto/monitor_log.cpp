#include "proto/monitor_log.hpp"

#include <cmath>
#include <stdexcept>

namespace gs::proto {

int monitor_log_cycles(double step_s) {
  const double cycles = std::round(step_s / 0.02);
  if (!(cycles >= 1.0 && cycles <= 100000.0 && std::abs(cycles * 0.02 - step_s) < 1e-9))
    throw std::invalid_argument("--monitor-log-step " + std::to_string(step_s) +
                                " must be a multiple of the 0.02 s cycle, 0.02..2000 s");
  return static_cast<int>(cycles);
}

namespace {

// the same tree with its transforms only, as an update (RDS) carries it
SceneNode transforms_of(const SceneNode& n) {
  SceneNode out;
  out.transform = n.transform;
  out.children.reserve(n.children.size());
  for (const auto& c : n.children) out.children.push_back(transforms_of(c));
  return out;
}

}  // namespace

std::vector<LogLine> split_log_lines(std::string_view text) {
  std::vector<LogLine> lines;
  std::size_t number = 0;
  while (!text.empty()) {
    ++number;
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty()) lines.push_back({number, line});
  }
  return lines;
}

bool LogSchedule::full_line(double now, std::uint64_t shape_version) {
  // NOTE: MonitorLogger::EndCycle: `mTime - mFullStateLoggedTime > 3.0` or the scene modified
  const bool full = !any_ || shape_version != shape_ || now - last_full_ > kMonitorLogFullEvery;
  if (full) {
    any_ = true;
    last_full_ = now;
    shape_ = shape_version;
  }
  return full;
}

std::optional<Error> StreamLog::feed(std::string_view text) {
  auto parsed = parse_monitor_message(text);
  if (!parsed) return parsed.error();
  MonitorMessage m = std::move(parsed).value();
  const EnvironmentHeader& h = m.header;
  // a full state replaces the graph and the header; an update changes what it carries
  if (m.scene && m.scene->full) {
    header_ = h;
    graph_ = std::move(*m.scene);
    ++shape_;
    return std::nullopt;
  }
  if (m.scene) {
    if (!graph_) return Error{0, "scene", "an update before any full state"};
    if (auto e = apply_scene_update(*graph_, *m.scene)) return e;
  }
  if (h.time) header_.time = h.time;
  if (h.half) header_.half = h.half;
  if (h.score_left) header_.score_left = h.score_left;
  if (h.score_right) header_.score_right = h.score_right;
  if (h.play_mode) header_.play_mode = h.play_mode;
  if (h.team_left) header_.team_left = h.team_left;
  if (h.team_right) header_.team_right = h.team_right;
  return std::nullopt;
}

std::string StreamLog::line(double now) {
  if (!graph_) return {};
  MonitorMessage m;
  if (schedule_.full_line(now, shape_)) {
    m.header = header_;
    m.scene = *graph_;
  } else {
    // an update's header: what changes from cycle to cycle
    m.header.time = header_.time;
    m.header.team_left = header_.team_left;
    m.header.team_right = header_.team_right;
    m.header.score_left = header_.score_left;
    m.header.score_right = header_.score_right;
    m.header.play_mode = header_.play_mode;
    SceneGraph update;
    update.full = false;
    update.version_major = graph_->version_major;
    update.version_minor = graph_->version_minor;
    for (const auto& n : graph_->nodes) update.nodes.push_back(transforms_of(n));
    m.scene = std::move(update);
  }
  return format_monitor_message(m);
}

}  // namespace gs::proto
