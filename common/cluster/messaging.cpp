#include "common/cluster/messaging.hpp"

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
