// An objective's evaluation that failed without a bug (an external command's exit status, time
// limit, missing or garbled fitness, a dead server): the client of Algorithm 3 counts it, keeps
// the particle's pbest and goes on (client.hpp).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace gs::cluster {

/// An evaluation that failed: the particle keeps its pbest, the swap counts it (PBest::failure)
/// and the run goes on. `kind` is a short word ("exit", "timeout", "no_fitness", "server", ...);
/// what() holds the whole reason for the client's log.
class EvaluationFailed : public std::runtime_error {
 public:
  EvaluationFailed(std::string kind, const std::string& reason) : std::runtime_error(reason), kind_(std::move(kind)) {}
  [[nodiscard]] const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
};

}  // namespace gs::cluster
