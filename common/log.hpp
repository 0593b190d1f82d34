// Logging setup for the executables: one named spdlog logger per subsystem (net, physics,
// walk, opt, ...). Libraries do not log; they return data or count events.
#pragma once

#include <memory>
#include <spdlog/spdlog.h>
#include <string>
#include <string_view>

namespace gs::log {

/// Sets the level of every logger (existing and future) from a name: trace, debug, info,
/// warn, error, critical, off. Throws std::invalid_argument naming the bad value.
void set_level(std::string_view level);

/// The logger of subsystem `name`, created on first use (colour on a terminal, to stderr).
[[nodiscard]] std::shared_ptr<spdlog::logger> get(const std::string& name);

}  // namespace gs::log
