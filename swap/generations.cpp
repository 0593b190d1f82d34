// The rounds of a generational swarm (swap.hpp): the swap asks its algorithm for a generation,
// hands the individuals to its clients, gathers their fitness values and tells the algorithm.
#include "swap/swap.hpp"

#include "common/cluster/messaging.hpp"
#include "common/swarm/exchange.hpp"
#include "common/timing.hpp"

#include <algorithm>
#include <chrono>

namespace gs::swap {

namespace {

using clock = timing::clock;
using timing::since;

}  // namespace

int Swap::run_generations() {
  // the algorithm: afresh, or (a restarted swap) from the state of the master's last closed round
  const bool restarted = resume_ && resume_->iteration > 0;
  if (restarted && !resume_->state.empty()) {
    generation_ = std::make_unique<swarm::Generational>(params(), options_.swarm_id, resume_->state);
    round_ = resume_->iteration;
    evaluations_ = resume_->evaluations;
    out_of_range_ = resume_->out_of_range;
    failed_ = resume_->failed;
    if (resume_->gbest && swarm::is_migration_round(params(), round_))
      (void)generation_->accept_migrant(swarm::PoolEntry{resume_->gbest->position, resume_->gbest->fitness});
    log_->info("swarm {}: the run is at round {}: joining it (restarted swap) with the {} state of round {}",
               options_.swarm_id, round_, swarm::to_string(params().algorithm), round_ - 1);
  } else {
    generation_ = std::make_unique<swarm::Generational>(params(), options_.swarm_id);
    if (restarted) {
      round_ = resume_->iteration;
      evaluations_ = resume_->evaluations;
      out_of_range_ = resume_->out_of_range;
      failed_ = resume_->failed;
      log_->warn("swarm {}: the run is at round {} but the master holds no state of this swarm: its {} starts afresh",
                 options_.swarm_id, round_, swarm::to_string(params().algorithm));
    }
  }
  log_->info("swarm {}: {} runs here, one generation of {} a round; waiting for clients", options_.swarm_id,
             swarm::to_string(params().algorithm), params().particles);
  started_ = true;
  wait_for_joins();

  // rounds: ask, evaluate on the clients, tell, report
  for (;; ++round_) {
    start_generation();
    gather_generation();
    if (interrupted_) {
      finish("swap interrupted");
      return 1;
    }
    std::vector<std::optional<double>> told;
    told.reserve(items_.size());
    for (const auto& item : items_) told.push_back(item.value);
    generation_->tell(told);
    std::optional<proto::GBest> g;
    if (!report_round(generation_->best(), generation_->save(), g)) return 0;
    if (g && swarm::is_migration_round(params(), round_ + 1)) {
      const bool took = generation_->accept_migrant(swarm::PoolEntry{g->position, g->fitness});
      log_->debug("swarm {}: gbest {} {:.6e} {}", options_.swarm_id, sense_.quantity, sense_.report(g->fitness),
                  took ? "replaces the worst individual" : "not taken");
    }
  }
}

void Swap::start_generation() {
  // the generation; individual j goes to client j, those out of the search range to nobody
  const auto& asked = generation_->ask();
  items_.assign(asked.size(), Item{});
  pending_.clear();
  for (auto& slot : slots_) slot.item = -1;
  for (std::size_t i = 0; i < asked.size(); ++i) {
    items_[i].position = asked[i];
    if (!swarm::in_search_range(params(), asked[i])) {
      items_[i].done = true;
      ++out_of_range_;
      continue;
    }
    auto& slot = slots_[i % slots_.size()];
    if (slot.session && !slot.lagging && slot.item < 0) {
      slot.item = static_cast<int>(i);
      peers_.send(*slot.session, proto::Evaluate{static_cast<int>(round_), static_cast<int>(i), asked[i]});
    } else {
      pending_.push_back(static_cast<int>(i));
    }
  }
  (void)dispatch();
}

int Swap::dispatch() {
  // every waiting individual to an idle client that is connected and not lagging
  int given = 0;
  for (std::size_t j = 0; j < slots_.size() && !pending_.empty(); ++j) {
    auto& slot = slots_[j];
    if (!slot.session || slot.lagging || slot.item >= 0) continue;
    while (!pending_.empty() && items_[static_cast<std::size_t>(pending_.front())].done) pending_.pop_front();
    if (pending_.empty()) break;
    const int i = pending_.front();
    pending_.pop_front();
    slot.item = i;
    peers_.send(*slot.session, proto::Evaluate{static_cast<int>(round_), i, items_[static_cast<std::size_t>(i)].position});
    ++given;
  }
  return given;
}

void Swap::release(int index) {
  // a client that left gives its individual back to the queue
  auto& slot = slots_[static_cast<std::size_t>(index)];
  if (slot.item >= 0 && !items_[static_cast<std::size_t>(slot.item)].done) pending_.push_front(slot.item);
  slot.item = -1;
  if (!stopped_) (void)dispatch();
}

void Swap::on_fitness(const std::shared_ptr<net::FramedSession>& s, int index, const proto::Fitness& f) {
  if (f.client_id != index)
    return peers_.refuse(s, "fitness of client " + std::to_string(f.client_id) + " on the link of client " +
                                std::to_string(index));
  if (f.iteration > round_ || (f.iteration == round_ && f.index >= static_cast<int>(items_.size())))
    return peers_.refuse(s, "fitness of individual " + std::to_string(f.index) + " of round " +
                                std::to_string(f.iteration) + " while gathering round " + std::to_string(round_));
  // every value is an evaluation (a failed one too, counted as such); one of this round that is
  // still missing is taken
  ++evaluations_;
  if (!f.failure.empty()) {
    ++failed_;
    log_->info("swarm {}: client {}'s evaluation of individual {} of round {} failed ({}); the algorithm is told the "
               "worst value",
               options_.swarm_id, index, f.index, f.iteration, f.failure);
  }
  auto& slot = slots_[static_cast<std::size_t>(index)];
  slot.lagging = false;
  if (f.iteration == round_) {
    auto& item = items_[static_cast<std::size_t>(f.index)];
    if (!item.done) {
      item.done = true;
      item.value = f.fitness;
      remember_measures(item.position, f.measures);
      round_fitness_s_ = std::max(round_fitness_s_, f.seconds);
      last_value_ = clock::now();
    }
    if (slot.item == f.index) slot.item = -1;
  }
  (void)dispatch();
}

void Swap::gather_generation() {
  // until every individual is in, moving those of silent clients to others after client_s
  const auto start = clock::now();
  last_value_ = start;
  for (;;) {
    const bool all = std::all_of(items_.begin(), items_.end(), [](const Item& i) { return i.done; });
    if (all || interrupted_) break;
    const double left = wire_->client_timeout_s - since(last_value_);
    if (left > 0.0) {
      run_for(left);
      continue;
    }
    for (std::size_t j = 0; j < slots_.size(); ++j) {
      auto& slot = slots_[j];
      if (slot.item < 0 || items_[static_cast<std::size_t>(slot.item)].done) continue;
      log_->warn("swarm {}: client {} did not send the fitness of individual {} of round {} within {} s; it goes to "
                 "another client",
                 options_.swarm_id, j, slot.item, round_, wire_->client_timeout_s);
      slot.lagging = true;
      pending_.push_back(slot.item);
      slot.item = -1;
    }
    if (dispatch() == 0) {
      int missing = 0;
      for (const auto& item : items_) missing += item.done ? 0 : 1;
      log_->warn("swarm {}: no client to evaluate the {} individuals of round {} still missing; the algorithm is told "
                 "they were not evaluated",
                 options_.swarm_id, missing, round_);
      break;
    }
    last_value_ = clock::now();
  }
  period_wait_s_ += since(start);
  period_fitness_s_ += round_fitness_s_;
  round_fitness_s_ = 0.0;
}

}  // namespace gs::swap
