// Recordings of a real rcssserver3d session in the proxy_record v1 format (scripts/proxy-record.py:
// a header line {"meta": ...}, then one JSON line per message {"cycle", "dir", "text"}) and their
// open-loop replay on a gaitswarm-sim over loopback, as /work/shared/tools/replay_walk.py does
// it: the agent's and the monitor's messages are sent at their cycles, and what the server sent
// the agent is returned per cycle.
#pragma once

#include <spdlog/sinks/null_sink.h>
#include <atomic>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "common/net/blocking_client.hpp"
#include "sim_server/net/server.hpp"

namespace gs::testing {

/// One recorded message: the perceptions counted so far, its direction (a2s, s2a, m2s, ...) and text.
struct RecordedRow {
  int cycle = 0;
  std::string dir;
  std::string text;
};

/// A recording: its header and its messages in order.
struct Recording {
  nlohmann::json meta;
  std::vector<RecordedRow> rows;
};

/// Reads tests/data/`name`; fails the test when it is missing.
inline Recording load_recording(const std::string& name) {
  std::ifstream in(std::string(GS_TEST_DATA_DIR) + "/" + name);
  REQUIRE(in.good());
  Recording rec;
  std::string line;
  std::getline(in, line);
  rec.meta = nlohmann::json::parse(line)["meta"];
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    rec.rows.push_back({j["cycle"].get<int>(), j["dir"].get<std::string>(), j.value("text", std::string())});
  }
  return rec;
}

/// The perceptions (cycle -> text) of a stream of rows.
inline std::map<int, std::string> recorded_perceptions(const std::vector<RecordedRow>& rows) {
  std::map<int, std::string> out;
  for (const RecordedRow& r : rows)
    if (r.dir == "s2a") out[r.cycle] = r.text;
  return out;
}

/// A gaitswarm-sim in sync mode on loopback (ports chosen by the system), on its own thread.
struct ReplayServer {
  net::asio::io_context io;
  std::unique_ptr<simnet::Server> server;
  std::thread thread;
  ReplayServer(const sim::SimModel& model, const sim::WorldOptions& world) {
    simnet::ServerOptions o;
    o.sync = true;
    o.bind = "127.0.0.1";
    o.agent_port = 0;
    o.monitor_port = 0;
    server = std::make_unique<simnet::Server>(
        io, model, world, o,
        std::make_shared<spdlog::logger>("replay", std::make_shared<spdlog::sinks::null_sink_mt>()));
    server->start();
    thread = std::thread([this] { io.run(); });
  }
  ReplayServer(const ReplayServer&) = delete;
  ReplayServer& operator=(const ReplayServer&) = delete;
  ~ReplayServer() {
    net::asio::post(io, [this] { server->stop(); });
    thread.join();
  }
};

/// Replays the agent's and the monitor's messages of `rec` at their cycles on a fresh
/// gaitswarm-sim in sync mode with `world` options, and returns what it sent the agent per cycle.
inline std::map<int, std::string> replay_recording(const sim::SimModel& model, const Recording& rec,
                                                   const sim::WorldOptions& world) {
  using namespace std::chrono_literals;
  ReplayServer sim(model, world);
  net::BlockingClient monitor("127.0.0.1", sim.server->monitor_port(), 2s);
  std::atomic<bool> done{false};
  // the monitor stream is read and dropped, so that the server never waits on it
  std::thread drain([&] {
    while (!done) {
      try {
        (void)monitor.try_receive(50ms);
      } catch (const net::NetError&) {
        return;
      }
    }
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& t;
    ~Join() {
      done = true;
      t.join();
    }
  } join{done, drain};
  net::BlockingClient agent("127.0.0.1", sim.server->agent_port(), 2s);
  int last = 0;
  for (const RecordedRow& r : rec.rows)
    if (r.dir == "s2a") last = std::max(last, r.cycle);
  std::map<int, std::string> got;
  int received = 0;
  for (const RecordedRow& r : rec.rows) {
    if (r.dir != "a2s" && r.dir != "m2s") continue;
    while (received < r.cycle) got[++received] = agent.receive(5s);
    if (r.dir == "m2s")
      monitor.send(r.text, 1s);
    else
      agent.send(r.text, 1s);
  }
  while (received < last) got[++received] = agent.receive(5s);
  return got;
}

}  // namespace gs::testing
