#include "swap/swap.hpp"

#include "common/cluster/messaging.hpp"
#include "common/log.hpp"
#include "common/net/blocking_client.hpp"
#include "common/swarm/exchange.hpp"
#include "common/files.hpp"
#include "common/timing.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace gs::swap {

namespace {

using clock = timing::clock;
using files::write_atomically;
using timing::since;

// " (+N positions out of the search range, not evaluated ...)" after an evaluation count; "" for 0
std::string out_of_range_note(std::int64_t n) {
  if (n == 0) return {};
  return fmt::format(" (+{} position{} out of the search range, not evaluated as in CLPSO)", n, n == 1 ? "" : "s");
}

}  // namespace

Swap::Swap(SwapOptions options)
    : options_(std::move(options)),
      log_(gs::log::get("swap")),
      acceptor_(net::listen_on(io_, options_.listen_host, options_.listen_port)),
      signals_(io_, SIGINT, SIGTERM),
      peers_(io_, options_.token, log_, "swarm " + std::to_string(options_.swarm_id) + ": ") {
  port_ = acceptor_.local_endpoint().port();
  if (!options_.port_file.empty()) write_atomically(options_.port_file, std::to_string(port_) + "\n");
  signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    log_->warn("swarm {}: signal {}, stopping", options_.swarm_id, sig);
    interrupted_ = true;
  });
}

Swap::~Swap() = default;

// ---- sessions -----------------------------------------------------------------------------------

void Swap::accept_next() {
  // the clients may come before the master's params: their dimension is checked once those came
  peers_.accept(
      acceptor_, wire_ ? static_cast<std::size_t>(params().dimension()) : 0,
      [this](const std::shared_ptr<net::FramedSession>& s, int& index, const proto::ClusterMessage& m) {
        on_message(s, index, m);
      },
      [this](net::FramedSession* s, int index, const std::string& reason) { on_close(s, index, reason); });
}

void Swap::on_close(net::FramedSession* s, int index, const std::string& reason) {
  if (index >= 0 && slots_[static_cast<std::size_t>(index)].session.get() == s) {
    slots_[static_cast<std::size_t>(index)].session.reset();
    if (generation_) {
      if (!stopped_) log_->warn("swarm {}: client {} left at round {} ({})", options_.swarm_id, index, round_, reason);
      release(index);
    } else if (!stopped_)
      log_->warn("swarm {}: client {} left at round {} ({}); its pbest {} {:.6g} stays in the pool", options_.swarm_id,
                 index, round_, reason, sense_.quantity, sense_.report(pool_[static_cast<std::size_t>(index)].fitness));
  }
}

void Swap::welcome(const std::shared_ptr<net::FramedSession>& s, int index) {
  proto::Welcome w;
  w.swarm_id = options_.swarm_id;
  w.client_id = index;
  w.params = *wire_;
  w.iteration = static_cast<int>(round_);
  if (generation_) {
    // a generational swarm's client gets the next individual waiting, if any
    peers_.send(*s, std::move(w));
    (void)dispatch();
    return;
  }
  if (resyncing_) {
    w.resync = true;
  } else if (round_ > 0) {
    w.pbest = cluster::to_wire(pool_[static_cast<std::size_t>(index)]);
    w.pool = cluster::to_wire(sent_pool_);
  }
  peers_.send(*s, std::move(w));
}

void Swap::on_message(const std::shared_ptr<net::FramedSession>& s, int& peer_index, const proto::ClusterMessage& m) {

  // first message: a client's hello
  if (peer_index < 0) {
    const auto* hello = std::get_if<proto::Hello>(&m.body);
    if (hello == nullptr) return peers_.refuse(s, "expected hello, got " + std::string(proto::cluster_type(m.body)));
    if (hello->role != proto::Role::client) return peers_.refuse(s, "only clients connect to a swap");
    if (stopped_) {
      peers_.send(*s, proto::Stop{stop_reason_});
      s->close("stopped", true);
      return;
    }
    int index = hello->client_id;
    if (index < 0) {
      for (std::size_t j = 0; j < slots_.size() && index < 0; ++j)
        if (!slots_[j].session) index = static_cast<int>(j);
      if (index < 0) return peers_.refuse(s, "no free client index (all " + std::to_string(slots_.size()) + " connected)");
    }
    if (index >= static_cast<int>(slots_.size()))
      return peers_.refuse(s, "client index " + std::to_string(index) + " is not below k = " + std::to_string(slots_.size()));
    auto& slot = slots_[static_cast<std::size_t>(index)];
    if (slot.session) return peers_.refuse(s, "client index " + std::to_string(index) + " is already connected");
    slot.session = s;
    slot.lagging = false;
    peer_index = index;
    welcome(s, index);
    log_->info("swarm {}: client {} joined from {} at round {}", options_.swarm_id, index, s->peer(), round_);
    return;
  }

  // then only its own pbests (fitness values, for a generational algorithm)
  const int index = peer_index;
  if (generation_) {
    const auto* f = std::get_if<proto::Fitness>(&m.body);
    if (f == nullptr) return peers_.refuse(s, "expected fitness, got " + std::string(proto::cluster_type(m.body)));
    return on_fitness(s, index, *f);
  }
  const auto* pb = std::get_if<proto::PBest>(&m.body);
  if (pb == nullptr) return peers_.refuse(s, "expected pbest, got " + std::string(proto::cluster_type(m.body)));
  if (pb->client_id != index)
    return peers_.refuse(s, "pbest of client " + std::to_string(pb->client_id) + " on the link of client " + std::to_string(index));
  if (pb->iteration > round_)
    return peers_.refuse(s, "pbest of round " + std::to_string(pb->iteration) + " while gathering round " + std::to_string(round_));
  auto& slot = slots_[static_cast<std::size_t>(index)];
  auto& held = pool_[static_cast<std::size_t>(index)];
  if (pb->held) {
    // a held pbest sent again after a resync welcome: no new evaluation
    if (resyncing_ && pb->iteration == round_ - 1) {
      held = swarm::PoolEntry{pb->position, pb->fitness};
      slot.delivered = round_ - 1;
    } else if (pb->fitness < held.fitness) {
      held = swarm::PoolEntry{pb->position, pb->fitness};
    }
    return;
  }
  if (pb->evaluated) ++evaluations_;
  else ++out_of_range_;
  if (!pb->failure.empty()) {
    ++failed_;
    log_->info("swarm {}: client {}'s evaluation of round {} failed ({}); its pbest stays", options_.swarm_id, index,
               pb->iteration, pb->failure);
  }
  remember_measures(pb->position, pb->measures);
  if (pb->iteration == round_) {
    held = swarm::PoolEntry{pb->position, pb->fitness};
    slot.delivered = round_;
    slot.lagging = false;
    round_fitness_s_ = std::max(round_fitness_s_, pb->seconds);
  } else if (pb->fitness < held.fitness) {
    // a late pbest: kept when it is better, so nothing found is lost
    held = swarm::PoolEntry{pb->position, pb->fitness};
  }
}

// ---- the event loop in steps ---------------------------------------------------------------------

void Swap::run_for(double seconds) {
  if (seconds <= 0.0) return;
  if (io_.stopped()) io_.restart();
  io_.run_one_for(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds)));
}

// a signal while the swap waits on the master (the blocking link): what unwinds run_rounds()
struct Interrupted {};

void Swap::serve_for(double seconds) {
  // the clients' links and the signals, for `seconds` (at least what is ready now)
  const auto start = clock::now();
  do {
    if (io_.stopped()) io_.restart();
    io_.poll();
    if (interrupted_) throw Interrupted{};
    if (since(start) < seconds) run_for(std::min(0.05, seconds - since(start)));
  } while (since(start) < seconds);
  if (interrupted_) throw Interrupted{};
}

proto::ClusterMessage Swap::receive_master(double seconds, std::size_t dimension) {
  // NOTE: the master link blocks; waiting in slices keeps the clients' links and SIGTERM served
  const auto start = clock::now();
  for (;;) {
    serve_for(0.0);
    const double left = seconds - since(start);
    const double slice = std::clamp(left, 0.0, 0.2);
    if (auto text = master_->try_receive(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(slice))))
      return cluster::checked(*text, master_->address(), options_.token, dimension);
    if (left <= 0.2)
      throw net::NetError(net::NetError::Kind::timeout,
                          "no message from " + master_->address() + " within " + std::to_string(seconds) + " s");
  }
}

void Swap::wait_for_joins() {
  // round 0 starts when all k clients are there, or after client_s with those that are
  const auto start = clock::now();
  for (;;) {
    int joined = 0;
    for (const auto& slot : slots_) joined += slot.session ? 1 : 0;
    if (joined == static_cast<int>(slots_.size()) || interrupted_) return;
    const double left = wire_->client_timeout_s - since(start);
    if (left <= 0.0) {
      log_->warn("swarm {}: {} of {} clients joined within {} s; starting with them", options_.swarm_id, joined,
                 slots_.size(), wire_->client_timeout_s);
      return;
    }
    run_for(left);
  }
}

int Swap::delivered(std::int64_t round, bool wait_for_lagging, bool& all) const {
  // the slots that delivered `round`; `all`: no connected slot (lagging ones too, if asked) is missing
  all = true;
  int got = 0;
  for (const auto& slot : slots_) {
    if (slot.delivered == round) ++got;
    else if (slot.session && (wait_for_lagging || !slot.lagging)) all = false;
  }
  return got;
}

void Swap::gather_held() {
  // a restarted swap: until every connected client sent the pbest it holds, or client_s
  const auto start = clock::now();
  for (;;) {
    bool all = true;
    const int got = delivered(round_ - 1, true, all);
    if ((all && got > 0) || interrupted_) break;
    const double left = wire_->client_timeout_s - since(start);
    if (left <= 0.0) {
      log_->warn("swarm {}: {} of {} clients sent the pbest they hold within {} s; the others keep their initial "
                 "positions in the pool", options_.swarm_id, got, slots_.size(), wire_->client_timeout_s);
      break;
    }
    run_for(left);
  }
}

void Swap::gather() {
  // until every connected, non-lagging client delivered round t (and at least one did), or client_s
  const auto start = clock::now();
  for (;;) {
    bool all = true;
    const int got = delivered(round_, false, all);
    if ((all && got > 0) || interrupted_) break;
    const double left = wire_->client_timeout_s - since(start);
    if (left <= 0.0) {
      for (std::size_t j = 0; j < slots_.size(); ++j) {
        auto& slot = slots_[j];
        if (slot.delivered == round_ || slot.lagging) continue;
        slot.lagging = slot.session != nullptr;
        log_->warn("swarm {}: client {} {} its pbest of round {} within {} s; going on with the held one, {} {:.6g}",
                   options_.swarm_id, j, slot.session ? "did not send" : "is gone and did not send", round_,
                   wire_->client_timeout_s, sense_.quantity, sense_.report(pool_[j].fitness));
      }
      break;
    }
    run_for(left);
  }
  period_wait_s_ += since(start);
  period_fitness_s_ += round_fitness_s_;
  round_fitness_s_ = 0.0;
}

// ---- the master link --------------------------------------------------------------------------------

void Swap::connect_master(double deadline_s) {
  const auto start = clock::now();
  auto backoff = std::chrono::milliseconds(100);
  for (;;) {
    try {
      master_ = std::make_unique<net::BlockingClient>(options_.master_host, options_.master_port, std::chrono::seconds(3));
      cluster::send(*master_, options_.token, proto::Hello{proto::Role::swap, options_.swarm_id, 0}, std::chrono::seconds(5));
      const double left = std::max(1.0, deadline_s - since(start));
      proto::ClusterMessage m = receive_master(left, 0);
      if (auto* e = std::get_if<proto::ErrorMessage>(&m.body)) throw std::runtime_error("the master refused swarm " + std::to_string(options_.swarm_id) + ": " + e->reason);
      if (auto* s = std::get_if<proto::Stop>(&m.body)) {
        stopped_ = true;
        stop_reason_ = s->reason;
        return;
      }
      auto* p = std::get_if<proto::Params>(&m.body);
      if (p == nullptr) throw std::runtime_error("expected params from the master, got " + std::string(proto::cluster_type(m.body)));
      if (wire_ && !(*p == *wire_)) throw std::runtime_error("the master sent other params than at the start");
      if (!wire_) wire_ = *p;
      // then where the run stands (used only before the rounds begin: by a swap restarted mid-run)
      proto::ClusterMessage r = receive_master(std::max(1.0, deadline_s - since(start)), 0);
      auto* resume = std::get_if<proto::Resume>(&r.body);
      if (resume == nullptr) throw std::runtime_error("expected resume from the master, got " + std::string(proto::cluster_type(r.body)));
      if (!started_) resume_ = *resume;
      return;
    } catch (const net::NetError& e) {
      master_.reset();
      if (since(start) > deadline_s)
        throw std::runtime_error("no master at " + options_.master_host + ":" + std::to_string(options_.master_port) +
                                 " within " + std::to_string(deadline_s) + " s: " + e.what());
      log_->debug("swarm {}: master: {}; trying again", options_.swarm_id, e.what());
      serve_for(std::chrono::duration<double>(backoff).count());
      backoff = std::min(backoff * 2, std::chrono::milliseconds(2000));
    }
  }
}

proto::ClusterBody Swap::exchange(const proto::LBest& lbest) {
  // send lBest, wait for gBest or stop; on a lost master reconnect and send it again
  const auto start = clock::now();
  for (;;) {
    try {
      if (!master_) {
        connect_master(std::max(1.0, wire_->master_timeout_s - since(start)));
        if (stopped_) return proto::Stop{stop_reason_};
      }
      cluster::send(*master_, options_.token, lbest, std::chrono::seconds(5));
      for (;;) {
        const double left = std::max(1.0, wire_->master_timeout_s - since(start));
        proto::ClusterMessage m = receive_master(left, static_cast<std::size_t>(params().dimension()));
        if (std::holds_alternative<proto::GBest>(m.body) || std::holds_alternative<proto::Stop>(m.body)) return m.body;
        if (std::holds_alternative<proto::Heartbeat>(m.body)) continue;
        throw std::runtime_error("expected gbest or stop from the master, got " + std::string(proto::cluster_type(m.body)));
      }
    } catch (const net::NetError& e) {
      master_.reset();
      if (since(start) > wire_->master_timeout_s)
        throw std::runtime_error("lost the master for " + std::to_string(wire_->master_timeout_s) + " s: " + e.what());
      log_->warn("swarm {}: master link lost at round {} ({}); reconnecting", options_.swarm_id, round_, e.what());
    }
  }
}

// ---- the run ---------------------------------------------------------------------------------------

void Swap::finish(const std::string& reason) {
  stopped_ = true;
  stop_reason_ = reason;
  for (auto& slot : slots_)
    if (slot.session) {
      peers_.send(*slot.session, proto::Stop{reason});
      slot.session->close("stopped", true);
    }
  // let the stop messages go out
  const auto start = clock::now();
  while (since(start) < 2.0) {
    bool open = false;
    for (const auto& slot : slots_) open = open || (slot.session && slot.session->is_open());
    if (!open) break;
    run_for(0.05);
  }
}

int Swap::run() {
  try {
    return run_rounds();
  } catch (const Interrupted&) {
    finish("swap interrupted");
    return 1;
  }
}

void Swap::remember_measures(const std::vector<double>& position, const proto::Measures& measures) {
  if (!measures.empty()) measures_[position] = measures;
}

bool Swap::report_round(const swarm::PoolEntry& lbest, std::string state, std::optional<proto::GBest>& gbest) {
  // the round's line; on a report round lBest to the master and gBest (or stop) back
  int connected = 0;
  for (const auto& slot : slots_) connected += slot.session ? 1 : 0;
  const bool report = (round_ + 1) % params().migration_period == 0 ||
                      (params().max_iterations > 0 && round_ >= params().max_iterations);
  log_->info("swarm {} round {}: {} evaluations{}, lbest {} {:.6e}, {}/{} clients connected", options_.swarm_id, round_,
             evaluations_, out_of_range_note(out_of_range_), sense_.quantity, sense_.report(lbest.fitness), connected,
             slots_.size());
  gbest.reset();
  if (!report) return true;
  proto::LBest lb{options_.swarm_id, static_cast<int>(round_), lbest.position, lbest.fitness,   evaluations_,
                  period_wait_s_,    period_fitness_s_,        out_of_range_,  failed_,      std::move(state)};
  if (auto it = measures_.find(lbest.position); it != measures_.end()) lb.measures = it->second;
  std::erase_if(measures_, [&](const auto& kv) {
    return kv.first != lbest.position &&
           std::none_of(pool_.begin(), pool_.end(), [&](const swarm::PoolEntry& e) { return e.position == kv.first; });
  });
  period_wait_s_ = period_fitness_s_ = 0.0;
  proto::ClusterBody reply = exchange(lb);
  if (auto* s = std::get_if<proto::Stop>(&reply)) {
    log_->info("swarm {}: stop after round {} ({})", options_.swarm_id, round_, s->reason);
    finish(s->reason);
    return false;
  }
  gbest = std::get<proto::GBest>(reply);
  return true;
}

int Swap::run_rounds() {
  accept_next();
  log_->info("swarm {}: listening on {}:{}", options_.swarm_id, options_.listen_host, port_);

  // the parameters from the master
  connect_master(options_.master_timeout_s);
  if (stopped_) {
    log_->info("swarm {}: the master says the run is over ({})", options_.swarm_id, stop_reason_);
    return 0;
  }
  sense_ = cluster::sense_of(*wire_);
  peers_.set_dimension(static_cast<std::size_t>(params().dimension()));
  if (options_.swarm_id >= params().swarms)
    throw std::runtime_error("swarm " + std::to_string(options_.swarm_id) + " is not below n = " + std::to_string(params().swarms));

  slots_.assign(static_cast<std::size_t>(params().particles), Slot{});
  if (swarm::is_generational(params().algorithm)) return run_generations();

  // every slot holds its particle's initial position until a pbest comes
  pool_.clear();
  for (int j = 0; j < params().particles; ++j) {
    const swarm::Particle p(params(), swarm::ParticleId{options_.swarm_id, j});
    pool_.push_back(p.pbest());
  }
  sent_pool_ = pool_;
  swarm::Rng swap_stream = swarm::swap_rng(params().seed, options_.swarm_id);
  log_->info("swarm {}: params received ({} swarms of {} particles, {} dimensions, objective {}: {}, {}); waiting for clients",
             options_.swarm_id, params().swarms, params().particles, params().dimension(), wire_->objective,
             sense_.quantity, sense_.word());
  round_ = 0;
  if (resume_ && resume_->iteration > 0) {
    // restarted mid-run: join at the master's round; the clients' held pbests rebuild the pool
    round_ = resume_->iteration;
    evaluations_ = resume_->evaluations;
    out_of_range_ = resume_->out_of_range;
    failed_ = resume_->failed;
    resyncing_ = true;
    log_->info("swarm {}: the run is at round {}: joining it (restarted swap); asking the clients for the pbests they hold",
               options_.swarm_id, round_);
  }
  started_ = true;
  wait_for_joins();
  if (resyncing_) {
    gather_held();
    resyncing_ = false;
    if (interrupted_) {
      finish("swap interrupted");
      return 1;
    }
    sent_pool_ = pool_;
    const std::size_t best = swarm::best_index(pool_);
    log_->info("swarm {}: pool rebuilt at round {}: lbest {} {:.6e}", options_.swarm_id, round_, sense_.quantity,
               sense_.report(pool_[best].fitness));
    const proto::LocalPool msg{static_cast<int>(round_), cluster::to_wire(pool_)};
    for (auto& slot : slots_)
      if (slot.session) peers_.send(*slot.session, msg);
  }

  // rounds
  for (;; ++round_) {
    gather();
    if (interrupted_) {
      finish("swap interrupted");
      return 1;
    }
    swarm::LocalPool pool = pool_;
    std::optional<proto::GBest> g;
    if (!report_round(pool[swarm::best_index(pool)], "", g)) return 0;
    if (g && swarm::is_migration_round(params(), round_ + 1)) {
      const std::size_t at = swarm::inject_migrant(pool, swarm::PoolEntry{g->position, g->fitness}, swap_stream);
      log_->debug("swarm {}: gbest {} {:.6e} replaces entry {}", options_.swarm_id, sense_.quantity,
                  sense_.report(g->fitness), at);
    }
    // the LocalPool to every client
    pool_ = pool;
    sent_pool_ = pool;
    const proto::LocalPool msg{static_cast<int>(round_ + 1), cluster::to_wire(pool)};
    for (auto& slot : slots_)
      if (slot.session) peers_.send(*slot.session, msg);
  }
}

}  // namespace gs::swap
