#include "master/master.hpp"

#include "common/cluster/messaging.hpp"
#include "common/files.hpp"
#include "common/formats.hpp"
#include "common/log.hpp"
#include "common/swarm/exchange.hpp"
#include "common/swarm/runner.hpp"
#include "common/timing.hpp"
#include "master/report.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace gs::master {

using nlohmann::json;

namespace {

using clock = timing::clock;
using files::write_atomically;
using timing::since;


}  // namespace

Master::Master(MasterOptions options)
    : options_(std::move(options)),
      log_(gs::log::get("master")),
      acceptor_(io_),
      signals_(io_, SIGINT, SIGTERM),
      peers_(io_, options_.token, log_) {
  if (options_.out_dir.empty()) throw std::invalid_argument("master: --out DIR is required");
  std::filesystem::create_directories(options_.out_dir);
  if (options_.resume) {
    load_checkpoint();
  } else {
    if (!options_.config) throw std::invalid_argument("master: no run config");
    wire_ = options_.config->wire;
    walk_ = options_.config->walk;
    sense_ = cluster::sense_of(wire_);
    // a new run starts a new history
    std::ofstream(std::filesystem::path(options_.out_dir) / "history.jsonl", std::ios::trunc);
  }
  swaps_.resize(static_cast<std::size_t>(params().swarms));
  acceptor_ = net::listen_on(io_, options_.listen_host, options_.listen_port);
  port_ = acceptor_.local_endpoint().port();
  if (!options_.port_file.empty()) write_atomically(options_.port_file, std::to_string(port_) + "\n");
  signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    log_->warn("signal {}: stopping the run", sig);
    interrupted_ = true;
  });
}

Master::~Master() = default;

// ---- sessions ----------------------------------------------------------------------------------------

void Master::accept_next() {
  peers_.accept(
      acceptor_, static_cast<std::size_t>(params().dimension()),
      [this](const std::shared_ptr<net::FramedSession>& s, int& index, const proto::ClusterMessage& m) {
        on_message(s, index, m);
      },
      [this](net::FramedSession* s, int index, const std::string& reason) { on_close(s, index, reason); });
}

void Master::on_close(net::FramedSession* s, int id, const std::string& reason) {
  if (id >= 0 && swaps_[static_cast<std::size_t>(id)].session.get() == s) {
    swaps_[static_cast<std::size_t>(id)].session.reset();
    if (!stopped_) log_->warn("swarm {} disconnected ({})", id, reason);
  }
}

void Master::on_message(const std::shared_ptr<net::FramedSession>& s, int& peer_index, const proto::ClusterMessage& m) {

  // first message: a swap's hello
  if (peer_index < 0) {
    const auto* hello = std::get_if<proto::Hello>(&m.body);
    if (hello == nullptr) return peers_.refuse(s, "expected hello, got " + std::string(proto::cluster_type(m.body)));
    if (hello->role != proto::Role::swap) return peers_.refuse(s, "only swaps connect to the master");
    if (hello->swarm_id < 0 || hello->swarm_id >= params().swarms)
      return peers_.refuse(s, "swarm " + std::to_string(hello->swarm_id) + " is not below n = " + std::to_string(params().swarms));
    auto& link = swaps_[static_cast<std::size_t>(hello->swarm_id)];
    if (link.session) return peers_.refuse(s, "swarm " + std::to_string(hello->swarm_id) + " is already connected");
    link.session = s;
    peer_index = hello->swarm_id;
    log_->info("swarm {} connected from {}", hello->swarm_id, s->peer());
    if (stopped_) {
      peers_.send(*s, proto::Stop{stop_reason_});
      s->close("stopped", true);
    } else if (params_out_) {
      peers_.send(*s, wire_);
      peers_.send(*s, resume_of(link));
      if (last_iteration_ >= 0)
        log_->info("swarm {} (re)joins at round {} (after iteration {}; a restarted swap rebuilds its pool from its clients)",
                   hello->swarm_id, last_iteration_ + 1, last_iteration_);
    }
    return;
  }

  // then only its own lBests
  const int id = peer_index;
  const auto* lb = std::get_if<proto::LBest>(&m.body);
  if (lb == nullptr) return peers_.refuse(s, "expected lbest, got " + std::string(proto::cluster_type(m.body)));
  if (lb->swarm_id != id)
    return peers_.refuse(s, "lbest of swarm " + std::to_string(lb->swarm_id) + " on the link of swarm " + std::to_string(id));
  auto& link = swaps_[static_cast<std::size_t>(id)];
  if (stopped_) {
    peers_.send(*s, proto::Stop{stop_reason_});
    return;
  }
  if (lb->round == collecting_) {
    link.pending = *lb;
    link.lost = false;
    return;
  }
  if (lb->round == last_iteration_ && last_gbest_) {
    // it missed the answer (we were down): the same gBest again
    log_->info("swarm {}: lbest of closed round {} answered again", id, lb->round);
    peers_.send(*s, *last_gbest_);
    return;
  }
  peers_.refuse(s, "lbest of round " + std::to_string(lb->round) + ", expected round " + std::to_string(collecting_));
}

// ---- rounds -----------------------------------------------------------------------------------------

void Master::run_for(double seconds) {
  if (seconds <= 0.0) return;
  if (io_.stopped()) io_.restart();
  io_.run_one_for(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds)));
}

std::int64_t Master::next_report(std::int64_t after) const {
  for (std::int64_t t = after + 1;; ++t)
    if ((t + 1) % params().migration_period == 0 || (params().max_iterations > 0 && t >= params().max_iterations)) return t;
}

proto::Resume Master::resume_of(const SwapLink& link) const {
  proto::Resume r;
  r.iteration = static_cast<int>(last_iteration_ + 1);
  r.evaluations = link.evaluations;
  r.out_of_range = link.out_of_range;
  r.failed = link.failed;
  // a generational swarm continues from its state of the last closed round, with that round's gBest
  if (swarm::is_generational(wire_.swarm.algorithm) && last_iteration_ >= 0) {
    r.state = link.state;
    if (last_gbest_) r.gbest = proto::PoolEntry{last_gbest_->position, last_gbest_->fitness};
  }
  return r;
}

double Master::elapsed() const { return seconds_before_ + since(start_); }

int Master::run() {
  start_ = clock::now();
  accept_next();
  log_->info("listening on {}:{} for {} swarms (objective {}: {}, {}; {} dimensions, {} particles each)",
             options_.listen_host, port_, params().swarms, wire_.objective, sense_.quantity, sense_.word(),
             params().dimension(), params().particles);

  // the n swaps, then the parameters
  const auto wait_start = clock::now();
  for (;;) {
    int connected = 0;
    for (const auto& l : swaps_) connected += l.session ? 1 : 0;
    if (connected == params().swarms || interrupted_) break;
    const double left = wire_.swap_timeout_s - since(wait_start);
    if (left <= 0.0) {
      if (connected == 0) {
        log_->error("no swap connected within {} s", wire_.swap_timeout_s);
        return 2;
      }
      log_->warn("{} of {} swaps connected within {} s; going on with them", connected, params().swarms, wire_.swap_timeout_s);
      break;
    }
    run_for(left);
  }
  params_out_ = true;
  for (auto& l : swaps_)
    if (l.session) {
      peers_.send(*l.session, wire_);
      peers_.send(*l.session, resume_of(l));
    }

  while (!stopped_) {
    // collect every lBest of the next report round
    collecting_ = next_report(last_iteration_);
    const auto round_start = clock::now();
    for (;;) {
      bool all = true;
      int got = 0;
      for (const auto& l : swaps_) {
        if (l.pending) ++got;
        else if (!l.lost) all = false;
      }
      if ((all && got > 0) || interrupted_) break;
      const double left = wire_.swap_timeout_s - since(round_start);
      if (left <= 0.0) {
        for (std::size_t s = 0; s < swaps_.size(); ++s)
          if (!swaps_[s].pending && !swaps_[s].lost) {
            swaps_[s].lost = true;
            log_->warn("swarm {} sent no lbest of round {} within {} s; going on without it", s, collecting_,
                       wire_.swap_timeout_s);
          }
        break;
      }
      run_for(left);
    }
    const double wait_s = since(round_start);
    if (interrupted_) {
      stopped_ = true;
      stop_reason_ = "master interrupted";
      for (auto& l : swaps_)
        if (l.session) peers_.send(*l.session, proto::Stop{stop_reason_});
      run_for(0.2);
      return 1;
    }
    const auto work_start = clock::now();

    // the ElitePool (the lBests that came), gBest, and the stop criterion
    std::vector<swarm::PoolEntry> elite;
    std::vector<const proto::LBest*> lbests;
    for (auto& l : swaps_) {
      lbests.push_back(l.pending ? &*l.pending : nullptr);
      if (!l.pending) continue;
      elite.push_back(swarm::PoolEntry{l.pending->position, l.pending->fitness});
      l.evaluations = l.pending->evaluations;
      l.out_of_range = l.pending->out_of_range;
      if (!l.pending->state.empty()) l.state = l.pending->state;
      l.failed = l.pending->failed;
    }
    if (elite.empty()) {
      log_->error("every swap is lost at round {}; the best so far is in {}", collecting_, options_.out_dir);
      return 2;
    }
    const swarm::PoolEntry gbest = swarm::choose_gbest(elite, &best_);
    const double previous = best_.fitness;
    ++round_;
    if (best_.position.empty() || gbest.fitness < best_.fitness) {
      best_ = gbest;
      best_measures_ = measures_at(lbests, best_.position);
      best_round_ = round_;
      best_iteration_ = collecting_;
    } else if (best_measures_.empty()) {
      best_measures_ = measures_at(lbests, best_.position);
    }
    const std::int64_t evaluations_before = evaluations_;
    evaluations_ = 0;
    out_of_range_ = 0;
    const std::int64_t failed_before = failed_;
    failed_ = 0;
    for (const auto& l : swaps_) {
      evaluations_ += l.evaluations;
      out_of_range_ += l.out_of_range;
      failed_ += l.failed;
    }
    const swarm::StopReason reason = swarm::stop_reason(params(), collecting_, evaluations_, best_.fitness);
    if (reason != swarm::StopReason::none) {
      stopped_ = true;
      stop_reason_ = std::string(swarm::to_string(reason));
    } else if (wire_.wall_seconds && elapsed() >= *wire_.wall_seconds) {
      stopped_ = true;
      stop_reason_ = "wall_seconds";
    }
    const std::int64_t first_iteration = last_iteration_ + 1;
    last_iteration_ = collecting_;
    last_gbest_ = proto::GBest{static_cast<int>(collecting_), gbest.position, gbest.fitness};

    // the history line, best.json and the checkpoint, before anyone hears of the round
    RoundRecord record;
    record.round = round_;
    record.iteration = collecting_;
    record.evaluations = evaluations_;
    record.out_of_range = out_of_range_;
    record.failed = failed_ - failed_before;
    record.failed_total = failed_;
    record.best = best_;
    record.best_measures = best_measures_;
    record.previous_best = previous;
    record.lbests = lbests;
    record.seconds = elapsed();
    record.round_seconds = wait_s + since(work_start);
    record.wait_seconds = wait_s;
    if (stopped_) record.stop = stop_reason_;
    // the rate over the time since the last history line (wall clock, so that after a resume it
    // also covers the master's downtime, in which the swaps finished the round they were in)
    record.wall_time = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    record.rate_per_minute = rate_per_minute(evaluations_ - evaluations_before,
                                             last_line_wall_ ? record.wall_time - *last_line_wall_ : record.round_seconds);
    last_line_wall_ = record.wall_time;
    write_best();
    record.work_seconds = since(work_start);
    const json h = history_line(record, sense_, walk_);
    {
      std::ofstream out(std::filesystem::path(options_.out_dir) / "history.jsonl", std::ios::app);
      out << h.dump() << '\n';
    }
    write_checkpoint(h);

    // the log line in the objective's sense, as the history line
    std::string lbest_text;
    for (const auto& f : h["lbest_fitness"]) {
      if (!lbest_text.empty()) lbest_text += ' ';
      lbest_text += f.is_number() ? fmt::format("{:.6g}", f.get<double>()) : std::string(1, '-');
    }
    std::string evaluations = evaluations_text(evaluations_, out_of_range_);
    if (failed_ > 0) evaluations += fmt::format(" ({} failed, {} in this round)", failed_, record.failed);
    std::string progress = iterations_text(first_iteration, collecting_, params().max_iterations);
    if (wire_.wall_seconds) progress += fmt::format(", {:.1f} of {:.4g} min", elapsed() / 60.0, *wire_.wall_seconds / 60.0);
    log_->info("round {} ({}): {}, lbest {} [{}], gbest {} {:.6g}{} ({}), {:.0f} evaluations/min", round_, progress,
               evaluations, sense_.quantity, lbest_text, sense_.quantity,
               sense_.report(best_.fitness), speed_text(best_measures_), change_text(previous, best_.fitness),
               record.rate_per_minute);

    // answers: gBest, or stop
    for (auto& l : swaps_) {
      if (!l.pending) continue;
      if (l.session) {
        if (stopped_) peers_.send(*l.session, proto::Stop{stop_reason_});
        else peers_.send(*l.session, *last_gbest_);
      }
      l.last = l.pending;
      l.pending.reset();
    }
  }

  // let the stop messages go out
  log_->info("run stopped ({}) after round {} (iteration {}): best {} {:.9g}{} ({}), {}, {:.1f} s", stop_reason_,
             round_, last_iteration_, sense_.quantity, sense_.report(best_.fitness), speed_text(best_measures_), sense_.word(),
             evaluations_text(evaluations_, out_of_range_), elapsed());
  for (auto& l : swaps_)
    if (l.session) l.session->close("stopped", true);
  const auto flush_start = clock::now();
  while (since(flush_start) < 2.0) {
    bool open = false;
    for (const auto& l : swaps_) open = open || (l.session && l.session->is_open());
    if (!open) break;
    run_for(0.05);
  }
  return 0;
}

// ---- files -----------------------------------------------------------------------------------------

void Master::write_best() const {
  json b;
  formats::stamp(b, formats::Kind::best);
  b["objective"] = wire_.objective;
  b["algorithm"] = swarm::to_string(wire_.swarm.algorithm);
  b["names"] = wire_.swarm.names;
  b["position"] = best_.position;
  b["round"] = best_round_;
  b["iteration"] = best_iteration_;
  b["evaluations"] = evaluations_;
  b["seed"] = wire_.swarm.seed;
  name_sense(b, sense_);
  b["fitness"] = reported(best_.fitness, sense_);
  b["out_of_range"] = out_of_range_;
  b["failed"] = failed_;
  if (!best_measures_.empty()) b["measures"] = best_measures_;
  if (walk_) {
    const auto speed = speed_of(best_measures_);
    b["speed"] = speed ? json(*speed) : json(nullptr);
    try {
      b["gait"] = gait_json_at(wire_, best_.position);
    } catch (const std::exception& e) {
      log_->warn("best.json: the best position is not a valid gait: {}", e.what());
    }
  }
  write_atomically(std::filesystem::path(options_.out_dir) / "best.json", b.dump(2) + "\n");
}

void Master::write_checkpoint(const json& history_line) const {
  json c;
  formats::stamp(c, formats::Kind::checkpoint);
  name_sense(c, sense_);
  c["params"] = json::parse(proto::to_json(proto::ClusterMessage{proto::kClusterProtocolVersion, "checkpoint", wire_}));
  c["walk"] = walk_;
  c["round"] = round_;
  c["iteration"] = last_iteration_;
  c["gbest"] = {{"round", last_gbest_->round}, {"position", last_gbest_->position},
                {"fitness", reported(last_gbest_->fitness, sense_)}};
  c["best"] = {{"position", best_.position}, {"fitness", reported(best_.fitness, sense_)}, {"round", best_round_},
               {"iteration", best_iteration_}};
  if (!best_measures_.empty()) c["best"]["measures"] = best_measures_;
  json evals = json::array(), skipped = json::array(), failed = json::array();
  for (const auto& l : swaps_) {
    evals.push_back(l.evaluations);
    skipped.push_back(l.out_of_range);
    failed.push_back(l.failed);
  }
  c["evaluations"] = evals;
  c["out_of_range"] = skipped;
  if (swarm::is_generational(wire_.swarm.algorithm)) {
    json states = json::array();
    for (const auto& l : swaps_) states.push_back(l.state.empty() ? json(nullptr) : json::parse(l.state));
    c["states"] = states;
  }
  c["failed"] = failed;
  c["seconds"] = elapsed();
  c["stopped"] = stopped_;
  c["stop_reason"] = stop_reason_;
  c["history_line"] = history_line;
  write_atomically(std::filesystem::path(options_.out_dir) / "checkpoint.json", c.dump() + "\n");
}

void Master::load_checkpoint() {
  const auto dir = std::filesystem::path(options_.out_dir);
  std::ifstream in(dir / "checkpoint.json");
  if (!in) throw std::runtime_error("--resume: no checkpoint.json in " + options_.out_dir);
  const std::string path = (dir / "checkpoint.json").string();
  const json read = json::parse(in, nullptr, false);
  if (read.is_discarded()) throw std::runtime_error("--resume: " + path + " is not JSON");
  // an older version is converted (versions 1 and 2 held the same keys; version 1 its fitness
  // values minimised), a newer one or another file refused, naming both (common/formats.hpp)
  json c;
  try {
    c = formats::upgrade(read, formats::Kind::checkpoint, path);
  } catch (const formats::FormatError& e) {
    throw std::runtime_error(std::string("--resume: ") + e.what());
  }
  // NOTE: the params message of a checkpoint of protocol version 1 reads as version 2 (every key
  // version 2 added is optional), so a run checkpointed by an older master resumes
  json params_message = c["params"];
  if (params_message.is_object()) params_message["version"] = proto::kClusterProtocolVersion;
  auto parsed = proto::parse_cluster_message(params_message.dump());
  if (!parsed || !std::holds_alternative<proto::Params>(parsed.value().body))
    throw std::runtime_error("--resume: the checkpoint's params do not parse");
  wire_ = std::get<proto::Params>(parsed.value().body);
  walk_ = c.value("walk", false);
  sense_ = cluster::sense_of(wire_);
  auto fitness_of = [this](const json& j) { return core_of(j, sense_); };
  round_ = c["round"].get<std::int64_t>();
  last_iteration_ = c["iteration"].get<std::int64_t>();
  last_gbest_ = proto::GBest{c["gbest"]["round"].get<int>(), c["gbest"]["position"].get<std::vector<double>>(),
                             fitness_of(c["gbest"]["fitness"])};
  best_ = swarm::PoolEntry{c["best"]["position"].get<std::vector<double>>(), fitness_of(c["best"]["fitness"])};
  best_round_ = c["best"]["round"].get<std::int64_t>();
  best_iteration_ = c["best"]["iteration"].get<std::int64_t>();
  if (c["best"].contains("measures")) best_measures_ = c["best"]["measures"].get<proto::Measures>();
  seconds_before_ = c["seconds"].get<double>();
  if (c.contains("history_line") && c["history_line"].contains("wall_time"))
    last_line_wall_ = c["history_line"]["wall_time"].get<double>();
  stopped_ = c.value("stopped", false);
  stop_reason_ = c.value("stop_reason", std::string());
  const auto evals = c["evaluations"].get<std::vector<std::int64_t>>();
  const auto skipped = c.value("out_of_range", std::vector<std::int64_t>{});
  const auto failed = c.value("failed", std::vector<std::int64_t>{});
  swaps_.resize(static_cast<std::size_t>(params().swarms));
  const json states = c.value("states", json::array());
  for (std::size_t s = 0; s < swaps_.size() && s < states.size(); ++s)
    if (states[s].is_object()) swaps_[s].state = states[s].dump();
  for (std::size_t s = 0; s < swaps_.size() && s < evals.size(); ++s) {
    swaps_[s].evaluations = evals[s];
    evaluations_ += evals[s];
    if (s < skipped.size()) {
      swaps_[s].out_of_range = skipped[s];
      out_of_range_ += skipped[s];
    }
    if (s < failed.size()) {
      swaps_[s].failed = failed[s];
      failed_ += failed[s];
    }
  }

  // the history ends exactly at the checkpoint's round: later or repeated lines go, a missing last
  // one comes back; older lines are rewritten in today's version (the run goes on in it)
  std::vector<std::string> kept;
  std::set<std::int64_t> seen;
  {
    std::ifstream h(dir / "history.jsonl");
    std::string line;
    for (int number = 1; std::getline(h, line); ++number) {
      const json read_line = json::parse(line, nullptr, false);
      if (read_line.is_discarded() || !read_line.is_object() || !read_line.contains("round")) continue;
      json j;
      try {
        j = formats::upgrade(read_line, formats::Kind::history,
                             (dir / "history.jsonl").string() + " line " + std::to_string(number));
      } catch (const formats::FormatError& e) {
        throw std::runtime_error(std::string("--resume: ") + e.what());
      }
      const auto r = j["round"].get<std::int64_t>();
      if (r > round_ || seen.count(r)) continue;
      seen.insert(r);
      kept.push_back(j.dump());
    }
  }
  if (!seen.count(round_)) kept.push_back(c["history_line"].dump());
  std::string text;
  for (const auto& l : kept) text += l + "\n";
  write_atomically(dir / "history.jsonl", text);
  log_->info("resuming {} at round {} (after iteration {}), best {} {:.9g} ({})", options_.out_dir, round_ + 1,
             last_iteration_, sense_.quantity, sense_.report(best_.fitness), sense_.word());
}

}  // namespace gs::master
