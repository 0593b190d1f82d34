#include "common/cluster/client.hpp"

#include "common/cluster/fixed_cost.hpp"
#include "common/cluster/sense.hpp"
#include "common/cluster/messaging.hpp"
#include "common/log.hpp"
#include "common/swarm/benchmarks.hpp"
#include "common/swarm/particle.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

namespace gs::cluster {

namespace {

using clock = std::chrono::steady_clock;

// what one connection ended with
enum class LinkEnd { stopped, lost };

struct ClientState {
  std::optional<proto::Params> wire;
  Objective objective;
  ClientResult result;
  bool connected = false;  // the last link got as far as a welcome
  std::optional<swarm::Particle> particle;  // this client's particle after its last recorded round
  MeasuresOf measures_of;                   // may be empty
  // the measures of the position they were measured at (the pbest's, once it is the pbest)
  std::vector<double> measured_position;
  proto::Measures measures;
};

// the measures of the last evaluation, or none
proto::Measures last_measures(const ClientState& st) { return st.measures_of ? st.measures_of() : proto::Measures{}; }

// a generational swarm's client: evaluates every position the swap sends, until stop
LinkEnd evaluate_for_swap(net::BlockingClient& link, const ClientOptions& o, ClientState& st, const proto::Welcome& w,
                          bool rejoining) {
  auto log = gs::log::get("client");
  const Sense sense = sense_of(*st.wire);
  const std::size_t dim = st.wire->swarm.lower.size();
  log->info("client {}/{} {} at round {} ({} asks, objective {}: {}, {})", w.swarm_id, w.client_id,
            rejoining || w.iteration > 0 ? "rejoined" : "joined", w.iteration, swarm::to_string(st.wire->swarm.algorithm), st.wire->objective,
            sense.quantity, sense.word());
  for (;;) {
    proto::ClusterMessage m = receive(link, o.token, seconds(o.wait_seconds), dim);
    if (auto* s = std::get_if<proto::Stop>(&m.body)) {
      st.result.stop_reason = s->reason;
      return LinkEnd::stopped;
    }
    auto* e = std::get_if<proto::Evaluate>(&m.body);
    if (e == nullptr) throw std::runtime_error("expected evaluate from the swap, got " + std::string(proto::cluster_type(m.body)));
    // NaN, and a failed evaluation (EvaluationFailed), go back as +inf: the swap tells the
    // algorithm the worst value
    const auto start = clock::now();
    double value = std::numeric_limits<double>::infinity();
    std::string failure;
    try {
      value = st.objective(e->position);
    } catch (const EvaluationFailed& f) {
      failure = f.kind();
      ++st.result.failed;
      log->warn("client {}/{} round {}: the evaluation failed ({}): {}", w.swarm_id, w.client_id, e->iteration,
                f.kind(), f.what());
    }
    const double spent = std::chrono::duration<double>(clock::now() - start).count();
    if (std::isnan(value)) value = std::numeric_limits<double>::infinity();
    ++st.result.evaluations;
    proto::Fitness f{w.client_id, e->iteration, e->index, value, spent, failure};
    if (failure.empty()) f.measures = last_measures(st);
    send(link, o.token, f, seconds(o.connect_seconds));
    ++st.result.rounds;
    if (st.result.rounds == 1 || value < st.result.best_fitness) st.result.best_fitness = value;
  }
}

// one connection: hello, welcome, then rounds until stop or a network failure
LinkEnd serve(const ClientOptions& o, const ObjectiveFactory& make_objective, ClientState& st, bool rejoining) {
  auto log = gs::log::get("client");
  net::BlockingClient link(o.host, o.port, seconds(o.connect_seconds));
  const auto io_timeout = seconds(o.connect_seconds);
  const auto wait = seconds(o.wait_seconds);
  send(link, o.token, proto::Hello{proto::Role::client, 0, o.client_id >= 0 ? o.client_id : st.result.client_id}, io_timeout);

  // the welcome: parameters and where to start
  proto::ClusterMessage first = receive(link, o.token, wait);
  if (auto* e = std::get_if<proto::ErrorMessage>(&first.body)) throw std::runtime_error("the swap refused us: " + e->reason);
  if (auto* s = std::get_if<proto::Stop>(&first.body)) {
    st.result.stop_reason = s->reason;
    return LinkEnd::stopped;
  }
  auto* w = std::get_if<proto::Welcome>(&first.body);
  if (w == nullptr) throw std::runtime_error("expected a welcome from the swap, got " + std::string(proto::cluster_type(first.body)));
  if (!st.wire) {
    st.wire = w->params;
    st.objective = make_objective(w->params);
    st.result.objective = w->params.objective;
  }
  const Sense sense = sense_of(*st.wire);
  st.result.sense = sense;
  st.connected = true;
  st.result.swarm_id = w->swarm_id;
  st.result.client_id = w->client_id;
  if (swarm::is_generational(st.wire->swarm.algorithm)) return evaluate_for_swap(link, o, st, *w, rejoining);
  const std::size_t dim = st.wire->swarm.lower.size();
  swarm::Particle particle(st.wire->swarm, swarm::ParticleId{w->swarm_id, w->client_id});
  std::int64_t t = w->iteration;

  // the next LocalPool (the newest, when several wait), or stop
  auto next_pool = [&]() -> std::optional<proto::LocalPool> {
    proto::ClusterMessage next = receive(link, o.token, wait, dim);
    for (;;) {
      auto more = link.try_receive(std::chrono::milliseconds(0));
      if (!more) break;
      auto m = proto::parse_cluster_message(*more, dim);
      if (!m || m.value().token != o.token) throw std::runtime_error("bad message from the swap");
      next = std::move(m).value();
      if (std::holds_alternative<proto::Stop>(next.body)) break;
    }
    if (auto* s = std::get_if<proto::Stop>(&next.body)) {
      st.result.stop_reason = s->reason;
      return std::nullopt;
    }
    auto* pool = std::get_if<proto::LocalPool>(&next.body);
    if (pool == nullptr) throw std::runtime_error("expected a local_pool from the swap, got " + std::string(proto::cluster_type(next.body)));
    return std::move(*pool);
  };

  if (w->resync) {
    // a restarted swap: send the pbest this client holds, then step with the pool it rebuilt
    const swarm::ParticleId id{w->swarm_id, w->client_id};
    const bool own = st.particle && st.particle->id().swarm == id.swarm && st.particle->id().index == id.index;
    if (own) particle = *st.particle;
    const auto& pb = particle.pbest();
    send(link, o.token, proto::PBest{w->client_id, static_cast<int>(t - 1), pb.position, pb.fitness, false, 0.0, true},
         io_timeout);
    log->info("client {}/{} resyncs a restarted swap at round {} with {} {} {:.6g}", w->swarm_id, w->client_id, t,
              own ? "its pbest" : "its initial position,", sense.quantity, sense.report(pb.fitness));
    const auto pool = next_pool();
    if (!pool) return LinkEnd::stopped;
    t = pool->iteration;
    particle.step(st.wire->swarm, to_swarm(pool->entries), t);
    ++st.result.rejoins;
  } else if (t > 0) {
    // rejoin: continue from the held pbest with the current LocalPool
    particle.rejoin(to_swarm(*w->pbest));
    particle.step(st.wire->swarm, to_swarm(w->pool), t);
    ++st.result.rejoins;
    log->info("client {}/{} rejoined at round {} from pbest {} {:.6g}", w->swarm_id, w->client_id, t, sense.quantity,
              sense.report(w->pbest->fitness));
  } else {
    log->info("client {}/{} joined{} (objective {}: {}, {})", w->swarm_id, w->client_id,
              rejoining ? " again at round 0" : "", st.wire->objective, sense.quantity, sense.word());
  }

  for (;;) {
    // evaluate (inside the search range only) and record
    // (a failed evaluation is a result: no value, the pbest stays, the swap hears why)
    std::optional<double> value;
    double spent = 0.0;
    bool evaluated = false;
    std::string failure;
    if (particle.in_range(st.wire->swarm)) {
      const auto start = clock::now();
      try {
        value = st.objective(particle.position());
      } catch (const EvaluationFailed& e) {
        failure = e.kind();
        ++st.result.failed;
        log->warn("client {}/{} round {}: the evaluation failed ({}): {}", w->swarm_id, w->client_id, t, e.kind(),
                  e.what());
      }
      spent = std::chrono::duration<double>(clock::now() - start).count();
      evaluated = true;
      ++st.result.evaluations;
    }
    const proto::Measures measured = value ? last_measures(st) : proto::Measures{};
    const bool improved = particle.record(st.wire->swarm, value);
    st.particle = particle;
    const auto& pb = particle.pbest();
    // this evaluation made the pbest: its measures are the pbest's (an adopted migrant has none)
    if (improved) {
      st.measured_position = pb.position;
      st.measures = measured;
    }
    proto::PBest sent{w->client_id, static_cast<int>(t), pb.position, pb.fitness, evaluated, spent, false, failure};
    if (pb.position == st.measured_position) sent.measures = st.measures;
    send(link, o.token, sent, io_timeout);
    ++st.result.rounds;
    st.result.best_fitness = pb.fitness;

    const auto pool = next_pool();
    if (!pool) return LinkEnd::stopped;
    t = pool->iteration;
    particle.step(st.wire->swarm, to_swarm(pool->entries), t);
  }
}

}  // namespace

ClientResult run_client(const ClientOptions& options, const ObjectiveFactory& make_objective,
                        const MeasuresOf& measures_of) {
  auto log = gs::log::get("client");
  ClientState st;
  st.measures_of = measures_of;
  st.result.client_id = options.client_id;
  bool rejoining = false;
  auto lost_since = clock::now();
  auto backoff = std::chrono::milliseconds(100);
  for (;;) {
    st.connected = false;
    try {
      if (serve(options, make_objective, st, rejoining) == LinkEnd::stopped) return st.result;
    } catch (const net::NetError& e) {
      // a lost swap: try again until reconnect_seconds have passed without a link
      if (st.connected) {
        lost_since = clock::now();
        backoff = std::chrono::milliseconds(100);
      }
      if (std::chrono::duration<double>(clock::now() - lost_since).count() > options.reconnect_seconds)
        throw std::runtime_error(std::string("lost the swap: ") + e.what());
      log->warn("client {}: {}; trying again", st.result.client_id, e.what());
      rejoining = true;
      std::this_thread::sleep_for(backoff);
      backoff = std::min(backoff * 2, std::chrono::milliseconds(2000));
      continue;
    }
  }
}

ObjectiveFactory benchmark_objective_factory() {
  return [](const proto::Params& p) -> Objective {
    const auto config = nlohmann::json::parse(p.objective_config, nullptr, false);
    std::uint64_t rotation = 2006;
    if (config.is_object() && config.contains("rotation_seed") && config["rotation_seed"].is_number_unsigned())
      rotation = config["rotation_seed"].get<std::uint64_t>();
    const auto fixed = parse_fixed_cost(p.objective);
    auto bench = swarm::make_benchmark(benchmark_of(p.objective), p.swarm.dimension(), rotation);
    if (!fixed) return [f = bench.function](std::span<const double> x) { return f(x); };
    // a fixed-cost objective: the wait, then the benchmark's value
    return [f = bench.function, cost = fixed->cost](std::span<const double> x) {
      std::this_thread::sleep_for(cost);
      return f(x);
    };
  };
}

}  // namespace gs::cluster
