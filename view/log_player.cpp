#include "view/log_player.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "proto/monitor_log.hpp"
#include "proto/monitor_messages.hpp"

namespace gs::view {

namespace {

// the most common advance of the game clock between two consecutive frames, when it runs
std::optional<double> game_clock_step(const std::vector<LogFrame>& frames) {
  std::map<long, int> counts;  // advance in 0.1 ms -> how often
  for (std::size_t k = 1; k < frames.size(); ++k) {
    if (!frames[k].game_time || !frames[k - 1].game_time) continue;
    const double d = *frames[k].game_time - *frames[k - 1].game_time;
    if (d > 1e-6 && d < 60.0) ++counts[std::lround(d * 1e4)];
  }
  if (counts.empty()) return std::nullopt;
  const auto best = std::max_element(counts.begin(), counts.end(),
                                     [](const auto& a, const auto& b) { return a.second < b.second; });
  return static_cast<double>(best->first) * 1e-4;
}

}  // namespace

LogPlayer::LogPlayer(std::string text, std::optional<double> step) : text_(std::move(text)) {
  if (step && !(*step > 0.0 && std::isfinite(*step)))
    throw std::invalid_argument("--log-step " + std::to_string(*step) + " must be a positive number of seconds");
  // every line parsed once: what it is and its game time; the ones that do not parse are left out
  for (const proto::LogLine& l : proto::split_log_lines(text_)) {
    auto m = proto::parse_monitor_message(l.text);
    if (!m) {
      problems_.push_back({l.number, m.error().message()});
      continue;
    }
    LogFrame f;
    f.line = l.number;
    f.offset = static_cast<std::size_t>(l.text.data() - text_.data());
    f.size = l.text.size();
    f.full = m.value().scene && m.value().scene->full;
    f.game_time = m.value().header.time;
    frames_.push_back(f);
  }
  if (frames_.empty()) {
    throw std::invalid_argument("no line of the log is a monitor message" +
                                (problems_.empty() ? std::string(" (it is empty)")
                                                   : " (line " + std::to_string(problems_.front().line) + ": " +
                                                         problems_.front().reason + ")"));
  }
  if (step) {
    step_ = *step;
    step_source_ = StepSource::flag;
  } else if (auto s = game_clock_step(frames_)) {
    step_ = *s;
    step_source_ = StepSource::game_time;
  } else {
    step_ = proto::kMonitorLogStep;
    step_source_ = StepSource::default_step;
  }
  misfit_reported_.assign(frames_.size(), false);
  seek_frame(0);
}

LogPlayer LogPlayer::load(const std::filesystem::path& path, std::optional<double> step) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("--log: cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return LogPlayer(ss.str(), step);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--log " + path.string() + ": " + e.what());
  }
}

void LogPlayer::seek(double t) {
  if (!(t > 0.0)) return seek_frame(0);  // also NaN
  // NOTE: a small allowance, so that t = k x step lands on frame k despite rounding
  const double k = std::floor(t / step_ + 1e-6);
  seek_frame(k >= static_cast<double>(frames_.size()) ? frames_.size() - 1 : static_cast<std::size_t>(k));
}

void LogPlayer::seek_frame(std::size_t k) {
  k = std::min(k, frames_.size() - 1);
  if (fed_ && k == current_) return;
  // from the last full state at or before k, unless the way on from here passes none
  std::size_t from = k;
  while (from > 0 && !frames_[from].full) --from;
  const bool forward = fed_ && k > current_ && from <= current_;
  if (!forward) {
    tracker_.reset();
    for (std::size_t i = from; i <= k; ++i) feed(i);
  } else {
    for (std::size_t i = current_ + 1; i <= k; ++i) feed(i);
  }
  current_ = k;
  fed_ = true;
  ++version_;
}

void LogPlayer::feed(std::size_t k) {
  auto m = proto::parse_monitor_message(text(k));
  if (!m) return;  // parsed when indexed; cannot happen
  if (tracker_.feed(m.value()) == FeedResult::need_full_state) {
    // an update that does not fit: told once per line, and the scene waits for the next full state
    ++misfits_;
    if (!misfit_reported_[k]) {
      misfit_reported_[k] = true;
      problems_.push_back({frames_[k].line, "an update that does not fit the scene: " + tracker_.last_error()});
    }
  }
}

std::string LogPlayback::control(std::string_view text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return "not a JSON object";
  if (j.contains("play")) {
    if (!j["play"].is_boolean()) return "play must be true or false";
    playing_ = j["play"].get<bool>();
    // play at the end starts over
    if (playing_ && player_.frame() + 1 >= player_.frames()) {
      player_.seek_frame(0);
      position_ = 0.0;
    }
  }
  if (j.contains("speed")) {
    if (!j["speed"].is_number()) return "speed must be a number";
    const double s = j["speed"].get<double>();
    if (!(s >= kMinSpeed && s <= kMaxSpeed)) return "speed " + std::to_string(s) + " is outside 0.25..8";
    speed_ = s;
  }
  if (j.contains("seek")) {
    if (!j["seek"].is_number()) return "seek must be a time in s";
    position_ = std::clamp(j["seek"].get<double>(), 0.0, player_.duration());
    player_.seek(position_);
  }
  if (j.contains("frame")) {
    if (!j["frame"].is_number_unsigned()) return "frame must be a frame index";
    player_.seek_frame(j["frame"].get<std::size_t>());
    position_ = player_.time();
  }
  if (j.contains("step")) {
    if (!j["step"].is_number_integer()) return "step must be a whole number of frames";
    const long n = static_cast<long>(player_.frame()) + j["step"].get<long>();
    player_.seek_frame(n < 0 ? 0 : static_cast<std::size_t>(n));
    position_ = player_.time();
    playing_ = false;
  }
  return {};
}

bool LogPlayback::advance(double wall_seconds) {
  if (!playing_ || !(wall_seconds > 0.0)) return false;
  const std::uint64_t before = player_.version();
  position_ = std::min(position_ + wall_seconds * speed_, player_.duration());
  player_.seek(position_);
  if (position_ >= player_.duration()) playing_ = false;
  return player_.version() != before;
}

std::string LogPlayback::frame_json() const {
  using nlohmann::json;
  const LogPlayer& p = player_;
  const LogFrame& f = p.frame_info(p.frame());
  json problems = json::array();
  for (std::size_t i = 0; i < p.problems().size() && i < 20; ++i)
    problems.push_back({{"line", p.problems()[i].line}, {"reason", p.problems()[i].reason}});
  const char* source = p.step_source() == StepSource::flag        ? "flag"
                       : p.step_source() == StepSource::game_time ? "game time"
                                                                  : "default";
  json j = {{"type", "log"},        {"file", file_},          {"frames", p.frames()},
            {"step", p.step()},     {"step_source", source},  {"duration", p.duration()},
            {"time", p.time()},     {"frame", p.frame()},     {"line", f.line},
            {"playing", playing_},  {"speed", speed_},        {"problems", problems},
            {"problem_count", p.problems().size()}};
  j["game_time"] = f.game_time ? json(*f.game_time) : json(nullptr);
  return j.dump();
}

}  // namespace gs::view
