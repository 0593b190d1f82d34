#include "common/cluster/wire.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace gs::cluster {

std::string resolve_token(const std::string& flag) {
  if (!flag.empty()) return flag;
  const char* env = std::getenv(kTokenVariable);
  if (env != nullptr && *env != '\0') return env;
  throw std::invalid_argument(std::string("no run token: pass --token or set ") + kTokenVariable);
}

swarm::Params to_swarm(const proto::Params& w) {
  swarm::Params p;
  p.algorithm = swarm::parse_algorithm(w.algorithm);
  p.algorithm_config = w.algorithm_config;
  p.swarms = w.n_swarms;
  p.particles = w.k_particles;
  p.migration_period = w.migration_period;
  p.refresh_gap = w.refreshing_gap;
  p.reset_on_improvement = w.reset_on_improvement;
  p.w0 = w.w0;
  p.w1 = w.w1;
  p.c1 = w.c1;
  p.c2 = w.c2;
  p.vmax_fraction = w.vmax_fraction;
  p.pc_formula = w.pc_formula == "code" ? swarm::PcFormula::code : swarm::PcFormula::paper;
  p.tournament_excludes_self = w.tournament_excludes_self;
  p.adopt_migrant = w.adopt_migrant;
  p.lower = w.lower;
  p.upper = w.upper;
  p.init_lower = w.init_lower;
  p.init_upper = w.init_upper;
  p.names = w.dimension_names;
  p.seed = w.seed;
  p.max_iterations = w.stop.max_iterations;
  p.max_evaluations = w.stop.max_evaluations;
  if (w.stop.target_fitness) p.target_fitness = *w.stop.target_fitness;
  swarm::validate(p);
  return p;
}

proto::Params to_wire(const swarm::Params& p, const std::string& objective,
                      const std::string& objective_config, std::optional<double> wall_seconds) {
  proto::Params w;
  w.n_swarms = p.swarms;
  w.k_particles = p.particles;
  w.migration_period = p.migration_period;
  w.refreshing_gap = p.refresh_gap;
  w.w0 = p.w0;
  w.w1 = p.w1;
  w.c1 = p.c1;
  w.c2 = p.c2;
  // dimension names: the core's, or x0, x1, ... for a benchmark
  w.dimension_names = p.names;
  if (w.dimension_names.empty())
    for (int d = 0; d < p.dimension(); ++d) {
      std::string name = std::to_string(d);
      name.insert(name.begin(), 'x');
      w.dimension_names.push_back(std::move(name));
    }
  w.lower = p.lower;
  w.upper = p.upper;
  w.seed = p.seed;
  w.stop.max_iterations = static_cast<int>(p.max_iterations);
  w.stop.max_evaluations = p.max_evaluations;
  if (p.target_fitness > -std::numeric_limits<double>::infinity()) w.stop.target_fitness = p.target_fitness;
  w.stop.wall_seconds = wall_seconds;
  w.objective = objective;
  w.algorithm = std::string(swarm::to_string(p.algorithm));
  w.algorithm_config = p.algorithm_config;
  w.pc_formula = p.pc_formula == swarm::PcFormula::code ? "code" : "paper";
  w.reset_on_improvement = p.reset_on_improvement;
  w.tournament_excludes_self = p.tournament_excludes_self;
  w.adopt_migrant = p.adopt_migrant;
  w.vmax_fraction = p.vmax_fraction;
  w.init_lower = p.init_lower;
  w.init_upper = p.init_upper;
  w.objective_config = objective_config;
  return w;
}

proto::PoolEntry to_wire(const swarm::PoolEntry& e) { return proto::PoolEntry{e.position, e.fitness}; }
swarm::PoolEntry to_swarm(const proto::PoolEntry& e) { return swarm::PoolEntry{e.position, e.fitness}; }

std::vector<proto::PoolEntry> to_wire(const swarm::LocalPool& pool) {
  std::vector<proto::PoolEntry> out;
  out.reserve(pool.size());
  for (const auto& e : pool) out.push_back(to_wire(e));
  return out;
}

swarm::LocalPool to_swarm(const std::vector<proto::PoolEntry>& pool) {
  swarm::LocalPool out;
  out.reserve(pool.size());
  for (const auto& e : pool) out.push_back(to_swarm(e));
  return out;
}

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

std::string envelope(const std::string& token, proto::ClusterBody body) {
  return proto::to_json(proto::ClusterMessage{proto::kClusterProtocolVersion, token, std::move(body)});
}

void send(net::BlockingClient& link, const std::string& token, proto::ClusterBody body,
          std::chrono::steady_clock::duration timeout) {
  link.send(envelope(token, std::move(body)), timeout);
}

proto::ClusterMessage receive(net::BlockingClient& link, const std::string& token,
                              std::chrono::steady_clock::duration timeout, std::size_t dimension) {
  return checked(link.receive(timeout), link.address(), token, dimension);
}

proto::ClusterMessage checked(const std::string& text, const std::string& from, const std::string& token,
                              std::size_t dimension) {
  auto m = proto::parse_cluster_message(text, dimension);
  if (!m) throw std::runtime_error("bad message from " + from + ": " + m.error().message());
  if (m.value().token != token) throw std::runtime_error("message from " + from + " with a wrong token");
  return std::move(m).value();
}

}  // namespace gs::cluster
