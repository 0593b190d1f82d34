#include "sim_server/serve.hpp"

#include <csignal>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "common/log.hpp"
#include "common/net/asio.hpp"
#include "sim_server/net/server.hpp"
#include "common/files.hpp"

namespace gs::sim {

int serve(const physics::SimModel& model, const physics::WorldOptions& world, const net::ServerOptions& options,
          const std::string& port_file) {
  auto log = gs::log::get("net");
  gs::net::asio::io_context io;
  net::Server server(io, model, world, options, log);
  if (!port_file.empty()) {
    // written whole, then renamed, so a reader never sees half a line
    files::write_atomically(port_file,
                            std::to_string(server.agent_port()) + ' ' + std::to_string(server.monitor_port()) + '\n');
  }
  // SIGINT and SIGTERM stop the server through the event loop
  gs::net::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    log->info("signal {}: stopping", sig);
    server.stop();
  });
  server.on_killsim([&] {
    server.stop();
    signals.cancel();
  });
  server.start();
  io.run();
  const auto& st = server.stats();
  log->info("{} cycles, {} agents served, {} dropped, {} bad messages, {} sync timeouts", st.cycles,
            st.agents_connected, st.agents_dropped, st.bad_messages, st.sync_timeouts);
  if (st.cycles > 0)
    log->info("per cycle: {:.3f} ms in the physics step, {:.3f} ms for perceptions and monitors", 1e3 * st.step_seconds / st.cycles,
              1e3 * (st.cycle_seconds - st.step_seconds) / st.cycles);
  return 0;
}

}  // namespace gs::sim
