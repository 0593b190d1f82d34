// What the three cluster processes share: the wire form of pool entries, the run token, and
// sending and receiving one message on a blocking link. (The run's parameters need no
// conversion: proto::Params carries the swarm core's swarm::Params as it is.)
#pragma once

#include "common/net/blocking_client.hpp"
#include "common/swarm/params.hpp"
#include "common/swarm/particle.hpp"
#include "proto/cluster_messages.hpp"

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace gs::cluster {

/// The environment variable a process reads the token from when --token is not given.
inline constexpr const char* kTokenVariable = "GAITSWARM_TOKEN";

/// The run token: `flag` when non-empty, else $GAITSWARM_TOKEN. Throws std::invalid_argument
/// when both are empty (every message must carry a token).
[[nodiscard]] std::string resolve_token(const std::string& flag);

/// One pool entry on the wire and back.
[[nodiscard]] proto::PoolEntry to_wire(const swarm::PoolEntry& entry);
[[nodiscard]] swarm::PoolEntry to_swarm(const proto::PoolEntry& entry);
[[nodiscard]] std::vector<proto::PoolEntry> to_wire(const swarm::LocalPool& pool);
[[nodiscard]] swarm::LocalPool to_swarm(const std::vector<proto::PoolEntry>& pool);

/// Seconds as a steady_clock duration.
[[nodiscard]] std::chrono::steady_clock::duration seconds(double s);

/// `body` in the envelope every cluster message carries (protocol version and `token`), as JSON
/// text. Throws std::invalid_argument when the message is not valid (see proto::to_json).
[[nodiscard]] std::string envelope(const std::string& token, proto::ClusterBody body);

/// Sends `body` with `token` on `link` within `timeout`. Throws net::NetError.
void send(net::BlockingClient& link, const std::string& token, proto::ClusterBody body,
          std::chrono::steady_clock::duration timeout);

/// Checks `text` received from `from`: it must parse (with `dimension` coordinates when
/// non-zero) and carry `token`. Throws std::runtime_error naming the reason.
[[nodiscard]] proto::ClusterMessage checked(const std::string& text, const std::string& from, const std::string& token,
                                            std::size_t dimension = 0);

/// Waits up to `timeout` for the next message on `link` and checks it: it must parse (with
/// `dimension` coordinates when non-zero) and carry `token`. Throws net::NetError on a network
/// failure and std::runtime_error naming the reason for a bad message (a peer we refuse).
[[nodiscard]] proto::ClusterMessage receive(net::BlockingClient& link, const std::string& token,
                                            std::chrono::steady_clock::duration timeout,
                                            std::size_t dimension = 0);

}  // namespace gs::cluster
