#include "view/app.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/robot_model.hpp"
#include "proto/monitor_messages.hpp"
#include "view/assets.hpp"
#include "view/frames.hpp"
#include "common/files.hpp"

namespace gs::view {

void AppOptions::validate() const {
  if (!(fps >= 1.0 && fps <= 120.0)) throw std::invalid_argument("--fps " + std::to_string(fps) + " must be in 1..120");
  if (run_poll.count() < 10) throw std::invalid_argument("run poll period under 10 ms");
  if (monitor_enabled) monitor.validate();
  if (own) own->validate();
  web.validate();
}

App::App(asio::io_context& io, AppOptions options, std::shared_ptr<spdlog::logger> log)
    : io_(io),
      options_((options.validate(), std::move(options))),
      log_(std::move(log)),
      web_(io, options_.web, load_assets(options_.three_dir, options_.web_dir)),
      link_(std::make_shared<MonitorLink>(io, options_.monitor)),
      frame_timer_(io),
      run_timer_(io),
      own_timer_(io) {
  if (!options_.run_dir.empty() && options_.compare.empty()) run_.emplace(options_.run_dir);
  if (options_.compare.size() >= 2) compare_.emplace(options_.compare);
  if (options_.own) own_ = std::make_unique<OwnSim>(*options_.own);
  last_status_ = std::make_shared<const std::string>(status_frame("connecting", "", 0));
  if (!options_.log_file.empty()) {
    playback_.emplace(LogPlayer::load(options_.log_file, options_.log_step), options_.log_file.string());
    const LogPlayer& p = playback_->player();
    log_->info("log {}: {} frames, {:.3f} s apart ({}), {:.1f} s", options_.log_file.string(), p.frames(), p.step(),
               p.step_source() == StepSource::flag ? "--log-step" : p.step_source() == StepSource::game_time
                                                                      ? "from the game clock"
                                                                      : "rcssserver3d's $monitorLoggerStep",
               p.duration());
    for (const auto& problem : p.problems())
      log_->warn("log {}: line {} left out: {}", options_.log_file.string(), problem.line, problem.reason);
    last_status_ = std::make_shared<const std::string>(
        status_frame("connected", "log " + options_.log_file.string(), p.frames()));
  }
}

void App::start() {
  web_.on_welcome([this] { return welcome(); });
  web_.on_event([this](const std::string& e) { log_->info("{}", e); });
  link_->on_frames([this](const std::vector<std::string_view>& frames) { on_frames(frames); });
  link_->on_state([this](LinkState s, const std::string& detail) { on_link(s, detail); });
  web_.on_message([this](const std::string& m) { on_log_control(m); });
  web_.start();
  if (options_.monitor_enabled && !own_ && !playback_) {
    link_->start();
    link_started_ = true;
  }
  if (!options_.port_file.empty()) {
    // written whole, then renamed, so a reader never sees half a number
    files::write_atomically(options_.port_file, std::to_string(web_.port()) + '\n');
  }
  if (compare_)
    log_->info("serving http://{}:{}/ (comparing {} runs)", options_.web.bind, web_.port(), options_.compare.size());
  else if (playback_)
    log_->info("serving http://{}:{}/ (playing the log {}{}{})", options_.web.bind, web_.port(),
               options_.log_file.string(), run_ ? ", run " : "", run_ ? run_->dir().string() : "");
  else
    log_->info("serving http://{}:{}/ (scene from the monitor at {}:{}{}{}{})", options_.web.bind, web_.port(),
               options_.monitor.host, options_.monitor.port, run_ ? ", run " : "", run_ ? run_->dir().string() : "",
               own_ ? ", walking " + own_->state().gait + " on the view's own simulator" : "");
  last_tick_ = std::chrono::steady_clock::now();
  tick();
  if (run_ || compare_) poll_run();
  if (own_) poll_own();
}

void App::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (playback_)
    log_->info("log: at frame {} of {}, {} lines left out; {} scene frames sent", playback_->player().frame() + 1,
               playback_->player().frames(), playback_->player().problems().size(), seq_);
  else
    log_->info("monitor: {} messages on {} connections, {} stale updates skipped, {} that did not parse; {} scene frames sent",
               link_->frames(), link_->connections(), skipped_frames_, bad_frames_, seq_);
  frame_timer_.cancel();
  run_timer_.cancel();
  own_timer_.cancel();
  if (own_) own_->stop();
  link_->stop();
  web_.stop();
}

std::vector<Frame> App::welcome() {
  std::vector<Frame> frames;
  HelloInfo info{playback_ ? "log " + options_.log_file.string()
                           : options_.monitor.host + ":" + std::to_string(options_.monitor.port),
                 run_ ? run_->dir().string() : ""};
  info.mode = compare_ ? "compare" : own_ ? "gait" : playback_ ? "log" : "sim";
  frames.push_back(std::make_shared<const std::string>(hello_frame(model::nao_models(), info)));
  if (options_.monitor_enabled || playback_) frames.push_back(last_status_);
  if (run_) frames.push_back(std::make_shared<const std::string>(run_frame(run_->state(), info.run, 0, true)));
  if (last_own_) frames.push_back(last_own_);
  if (last_compare_) frames.push_back(last_compare_);
  if (playback_ && !log_started_) {
    log_started_ = true;
    (void)playback_->control(R"({"play":true})");
  }
  if (playback_) frames.push_back(std::make_shared<const std::string>(playback_->frame_json()));
  if (last_scene_) frames.push_back(last_scene_);
  return frames;
}

void App::on_link(LinkState state, const std::string& detail) {
  const char* name = state == LinkState::connected ? "connected" : state == LinkState::lost ? "lost" : "connecting";
  if (state == LinkState::connected) {
    log_->info("monitor: {}", detail);
    last_failure_.clear();
    tracker_.reset();
    asked_full_ = false;
    sent_messages_ = ~std::uint64_t{0};
  } else if (state == LinkState::lost) {
    // the first failure of a kind is a warning; the same failure again while retrying is not news
    if (detail != last_failure_) log_->warn("monitor: {}; trying again", detail);
    else log_->debug("monitor: {}; trying again", detail);
    last_failure_ = detail;
  }
  last_status_ = std::make_shared<const std::string>(status_frame(name, detail, link_->frames()));
  web_.send_all(last_status_);
}

void App::on_frames(const std::vector<std::string_view>& frames) {
  // NOTE: when every update carries every transform (gaitswarm-sim's do), the newest update of a
  // batch makes the others moot: only it is parsed, after the batch's last full state if any
  std::size_t last_full = frames.size();
  if (tracker_.updates_complete() && frames.size() > 1) {
    for (std::size_t i = frames.size(); i-- > 0;) {
      if (frames[i].find("(RSG ") != std::string_view::npos) {
        last_full = i;
        break;
      }
    }
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (tracker_.updates_complete() && i + 1 < frames.size() && i != last_full) {
      ++skipped_frames_;
      continue;
    }
    const std::string_view text = frames[i];
    auto message = proto::parse_monitor_message(text);
    if (!message) {
      // a message that does not parse is skipped; the next ones may be fine
      if (++bad_frames_ <= 5 || bad_frames_ % 1000 == 0)
        log_->warn("monitor: skipped a message that does not parse ({} so far): {}", bad_frames_,
                   message.error().message());
      continue;
    }
    const FeedResult r = tracker_.feed(message.value());
    if (r == FeedResult::need_full_state && !asked_full_) {
      log_->debug("monitor: {}; asking for the full state", tracker_.last_error());
      link_->send("(reqfullstate)");
      asked_full_ = true;
    } else if (r == FeedResult::applied && message.value().scene->full) {
      asked_full_ = false;
    }
  }
}

void App::tick() {
  if (stopped_) return;
  if (playback_) tick_log();
  // a scene frame when messages came since the last one
  if (!playback_ && tracker_.has_graph() && tracker_.messages() != sent_messages_) {
    sent_messages_ = tracker_.messages();
    ParticleLookup lookup;
    if (run_) lookup = [this](const std::string& side, int unum) { return run_->particle_of(side, unum); };
    last_scene_ = std::make_shared<const std::string>(scene_frame(tracker_.view(), ++seq_, lookup));
    web_.send_scene(last_scene_);
  }
  frame_timer_.expires_after(std::chrono::microseconds(static_cast<long>(std::llround(1e6 / options_.fps))));
  frame_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) tick();
  });
}

void App::poll_own() {
  if (stopped_ || !own_) return;
  const std::string detail = own_->state().detail;
  const bool changed = own_->poll();
  if (!link_started_ && own_->sim_up()) {
    link_->start();
    link_started_ = true;
  }
  if (changed || !last_own_) {
    const OwnState& s = own_->state();
    // a child that died or a gait that changed is news for the log too
    if (s.detail != detail && !s.detail.empty()) {
      if (s.phase == "stopped") log_->error("own simulator: {}", s.detail);
      else if (s.phase == "restarting") log_->warn("own simulator: {}", s.detail);
      else log_->info("own simulator: {}", s.detail);
    }
    last_own_ = std::make_shared<const std::string>(own_frame(s));
    web_.send_all(last_own_);
  }
  own_timer_.expires_after(std::chrono::milliseconds(100));
  own_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) poll_own();
  });
}

void App::tick_log() {
  // playback moves on by the wall time since the last tick; the log frame goes with every new
  // scene frame, so that the time bar shows the scene's time
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_tick_).count();
  last_tick_ = now;
  const bool was_playing = playback_->playing();
  playback_->advance(dt);
  LogPlayer& p = playback_->player();
  const bool moved = p.version() != sent_version_;
  if (moved && p.tracker().has_graph()) {
    ParticleLookup lookup;
    if (run_) lookup = [this](const std::string& side, int unum) { return run_->particle_of(side, unum); };
    last_scene_ = std::make_shared<const std::string>(scene_frame(p.tracker().view(), ++seq_, lookup));
    web_.send_scene(last_scene_);
  }
  sent_version_ = p.version();
  if (moved || was_playing != playback_->playing())
    web_.send_all(std::make_shared<const std::string>(playback_->frame_json()));
}

void App::on_log_control(const std::string& message) {
  if (!playback_) return;
  const auto j = nlohmann::json::parse(message, nullptr, false);
  if (!j.is_object() || !j.contains("log")) return;
  if (const std::string why = playback_->control(j["log"].dump()); !why.empty()) log_->warn("log control {}: {}", message, why);
  web_.send_all(std::make_shared<const std::string>(playback_->frame_json()));
}

void App::poll_run() {
  if (stopped_ || !(run_ || compare_)) return;
  if (compare_ && compare_->poll()) {
    last_compare_ = std::make_shared<const std::string>(compare_->frame());
    web_.send_all(last_compare_);
  }
  if (run_ && run_->poll()) {
    const auto& state = run_->state();
    const bool reset = run_->restarted() || rows_sent_ > state.rounds.size();
    web_.send_all(std::make_shared<const std::string>(run_frame(state, run_->dir().string(), rows_sent_, reset)));
    if (reset) log_->info("run: history.jsonl started over ({} rounds)", state.rounds.size());
    // a record of a format this program does not read: said once per new reason
    if (state.refused && state.refused != refused_logged_) log_->error("run: not shown: {}", *state.refused);
    refused_logged_ = state.refused;
    rows_sent_ = state.rounds.size();
  }
  run_timer_.expires_after(options_.run_poll);
  run_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) poll_run();
  });
}

}  // namespace gs::view
