// Elapsed wall time for logs and timeouts (steady clock: not moved by clock changes).
#pragma once

#include <chrono>

namespace gs::timing {

using clock = std::chrono::steady_clock;

/// Seconds from `start` to now.
[[nodiscard]] inline double since(clock::time_point start) {
  return std::chrono::duration<double>(clock::now() - start).count();
}

}  // namespace gs::timing
