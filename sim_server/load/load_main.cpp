// gaitswarm-sim-load: a small load client for any rcssserver3d-compatible server (gaitswarm-sim
// or the real one). N agents create robots, join, beam, then each cycle answer their perception
// with zero effectors (or, with --active, head and arm joints oscillating so the bodies stay
// awake) and (syn). Prints one JSON line: cycles_per_s and real_time_factor (simulated seconds,
// from the server's (time (now T)), per wall second), over the measured cycles.
//
// Joining works with the real server's sync mode, where the world advances only once every
// connected agent has sent (syn) and a new robot's first perception comes only when the world
// has advanced: the agents join one at a time, and while the next one waits for its first
// perception every agent already in answers each of its perceptions at once (init, then beam,
// then (syn)), so that the world keeps going.
//
// With --loopback-floor it measures the floor under any of that instead: a child process
// answers every 300-byte frame with a 1500-byte frame over loopback TCP, doing nothing else;
// round_trips_per_s is the most cycles per second that one sync-mode agent (another process than
// the server) could see on this machine.
#include <algorithm>
#include <array>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "common/net/asio.hpp"
#include "common/net/blocking_client.hpp"
#include "proto/agent_messages.hpp"
#include "proto/framing.hpp"

namespace po = boost::program_options;
using namespace std::chrono_literals;

namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

// reads until `decoder` has one whole frame (the peers take turns, so nothing follows it);
// false when the peer closed or sent a bad frame
bool read_frame(tcp::socket& s, gs::proto::FrameDecoder& decoder, std::array<char, 4096>& buf) {
  for (;;) {
    boost::system::error_code ec;
    const std::size_t n = s.read_some(asio::buffer(buf), ec);
    if (ec) return false;
    std::string_view chunk(buf.data(), n);
    while (!chunk.empty()) {
      const auto r = decoder.feed(chunk);
      chunk.remove_prefix(r.consumed);
      if (r.status == gs::proto::FrameStatus::bad) return false;
      if (r.status == gs::proto::FrameStatus::complete) return true;
    }
  }
}

nlohmann::json loopback_floor(int rounds) {
  asio::io_context io;
  tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::address_v4::loopback(), 0));
  const pid_t peer = fork();
  if (peer < 0) throw std::runtime_error("loopback floor: fork failed");
  if (peer == 0) {
    try {
      tcp::socket s = acceptor.accept();
      s.set_option(tcp::no_delay(true));
      const std::string answer = gs::proto::encode_frame(std::string(1500, 'p'));
      gs::proto::FrameDecoder decoder;
      std::array<char, 4096> buf;
      while (read_frame(s, decoder, buf)) asio::write(s, asio::buffer(answer));
    } catch (...) {
    }
    _exit(0);
  }
  const tcp::endpoint where = acceptor.local_endpoint();
  acceptor.close();
  tcp::socket c(io);
  c.connect(where);
  c.set_option(tcp::no_delay(true));
  const std::string ask = gs::proto::encode_frame(std::string(300, 'a'));
  gs::proto::FrameDecoder decoder;
  std::array<char, 4096> buf;
  auto round_trip = [&] {
    asio::write(c, asio::buffer(ask));
    if (!read_frame(c, decoder, buf)) throw std::runtime_error("loopback floor: the peer closed");
  };
  for (int i = 0; i < 200; ++i) round_trip();  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < rounds; ++i) round_trip();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.close();
  waitpid(peer, nullptr, 0);
  return {{"loopback_floor", true}, {"rounds", rounds}, {"wall_s", wall}, {"round_trips_per_s", rounds / wall},
          {"round_trip_us", 1e6 * wall / rounds}};
}

struct LoadAgent {
  std::unique_ptr<gs::net::BlockingClient> client;
  gs::proto::Perception perception;
  gs::proto::SexpTree scratch;
  int received = 0;  // perceptions so far
};

double parse(LoadAgent& a, const std::string& text) {
  if (auto err = gs::proto::parse_perception_into(text, a.perception, a.scratch))
    throw std::runtime_error("a perception does not parse: " + err->message());
  ++a.received;
  return a.perception.time.value_or(0.0);
}

double receive(LoadAgent& a, std::chrono::milliseconds timeout) { return parse(a, a.client->receive(timeout)); }

// what agent `i` answers to its perception number a.received while it joins: init to the
// first, a beam to the second (side by side on the own half, 11 per team), nothing after
std::string joining_reply(const LoadAgent& a, int i, bool sync) {
  std::vector<gs::proto::Command> c;
  if (a.received == 1) c.emplace_back(gs::proto::InitCommand{0, i < 11 ? "Load" : "Load2"});
  if (a.received == 2) c.emplace_back(gs::proto::BeamCommand{-2.0 - (i % 11), -8.0 + 1.5 * (i % 11), 0.0});
  if (sync) c.emplace_back(gs::proto::SynCommand{});
  return gs::proto::format_commands(c);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    po::options_description desc(
        "gaitswarm-sim-load: load an rcssserver3d-compatible server with N agents and print one JSON line\n"
        "usage: gaitswarm-sim-load [options]");
    desc.add_options()("help,h", "show this help")
        ("host", po::value<std::string>()->default_value("127.0.0.1"), "server address")
        ("port", po::value<unsigned short>()->default_value(3100), "agent port")
        ("agents", po::value<int>()->default_value(1), "number of agents (1..22; 12 and up join a second team)")
        ("cycles", po::value<int>()->default_value(1000), "cycles to measure")
        ("warmup", po::value<int>()->default_value(50), "cycles before measuring (the robots land)")
        ("type", po::value<int>()->default_value(0), "robot type 0..4")
        ("active", "keep the head and arm joints oscillating (bodies stay awake)")
        ("no-sync", "do not send (syn) (a server in real-time mode)")
        ("timeout-ms", po::value<int>()->default_value(10000), "longest wait for any message")
        ("loopback-floor", "no server: time --cycles bare loopback round trips of perception-sized frames");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    po::notify(vm);
    if (vm.count("loopback-floor")) {
      std::cout << loopback_floor(std::max(1, vm["cycles"].as<int>())).dump() << std::endl;
      return 0;
    }
    const int n = vm["agents"].as<int>();
    const int cycles = vm["cycles"].as<int>();
    const int warmup = vm["warmup"].as<int>();
    const int type = vm["type"].as<int>();
    const bool active = vm.count("active") > 0;
    const bool sync = vm.count("no-sync") == 0;
    const auto timeout = std::chrono::milliseconds(vm["timeout-ms"].as<int>());
    if (n < 1 || n > 22) throw std::invalid_argument("--agents " + std::to_string(n) + " must be in 1..22");
    if (cycles < 1) throw std::invalid_argument("--cycles must be at least 1");
    if (warmup < 0) throw std::invalid_argument("--warmup must be at least 0");
    if (type < 0 || type > 4) throw std::invalid_argument("--type " + std::to_string(type) + " must be in 0..4");

    // join one at a time: while agent i waits for its first perception, the agents already in
    // answer every perception at once, so that a server that waits for all of them goes on
    std::vector<LoadAgent> agents(static_cast<std::size_t>(n));
    gs::proto::SceneCommand scene{type == 0 ? "rsg/agent/nao/nao.rsg" : "rsg/agent/nao/nao_hetero.rsg",
                                  type == 0 ? std::nullopt : std::optional<int>(type)};
    auto answer_pending = [&](int upto) {
      bool any = false;
      for (int k = 0; k < upto; ++k) {
        auto& a = agents[static_cast<std::size_t>(k)];
        while (auto text = a.client->try_receive(std::chrono::milliseconds(0))) {
          parse(a, *text);
          a.client->send(joining_reply(a, k, sync), timeout);
          any = true;
        }
      }
      return any;
    };
    for (int i = 0; i < n; ++i) {
      auto& a = agents[static_cast<std::size_t>(i)];
      a.client = std::make_unique<gs::net::BlockingClient>(vm["host"].as<std::string>(), vm["port"].as<unsigned short>(),
                                                           timeout);
      a.client->send(gs::proto::format_commands({scene}), timeout);
      const auto deadline = std::chrono::steady_clock::now() + timeout;
      for (;;) {
        if (auto text = a.client->try_receive(std::chrono::milliseconds(1))) {
          parse(a, *text);
          a.client->send(joining_reply(a, i, sync), timeout);
          break;
        }
        answer_pending(i);
        if (std::chrono::steady_clock::now() > deadline)
          throw std::runtime_error("agent " + std::to_string(i + 1) + " got no first perception within " +
                                   std::to_string(timeout.count()) + " ms");
      }
    }
    // every agent past its beam: then each has answered all it got, and the cycles go in lockstep
    for (auto deadline = std::chrono::steady_clock::now() + timeout;;) {
      bool behind = false;
      for (const auto& a : agents) behind = behind || a.received < 3;
      if (!behind) break;
      if (!answer_pending(n)) std::this_thread::sleep_for(std::chrono::microseconds(200));
      if (std::chrono::steady_clock::now() > deadline) {
        std::string counts;
        for (const auto& a : agents) counts += " " + std::to_string(a.received);
        throw std::runtime_error("the agents did not all join within " + std::to_string(timeout.count()) +
                                 " ms (perceptions per agent:" + counts + ")");
      }
    }
    // and at the same cycle: the newest perception any agent has answered is on its way to the others
    double newest = 0.0;
    for (const auto& a : agents) newest = std::max(newest, a.perception.time.value_or(0.0));
    for (int k = 0; k < n; ++k) {
      auto& a = agents[static_cast<std::size_t>(k)];
      while (a.perception.time.value_or(0.0) < newest - 1e-6) {
        receive(a, timeout);
        a.client->send(joining_reply(a, k, sync), timeout);
      }
    }

    // cycle: every agent reads its perception and answers
    std::string out;
    double sim_start = 0.0, sim_end = 0.0;
    auto wall_start = std::chrono::steady_clock::now();
    for (int c = 0; c < warmup + cycles; ++c) {
      if (c == warmup) wall_start = std::chrono::steady_clock::now();
      const double phase = 2.0 * std::numbers::pi * c / 50.0;
      for (auto& a : agents) {
        const double t = receive(a, timeout);
        if (c == warmup && &a == &agents.front()) sim_start = t;
        sim_end = t;
        out.clear();
        const double s = active ? std::sin(phase) : 0.0;
        gs::proto::format_command(gs::proto::HingeCommand{"he1", s}, out);
        gs::proto::format_command(gs::proto::HingeCommand{"lae1", 2.0 * s}, out);
        gs::proto::format_command(gs::proto::HingeCommand{"rae1", -2.0 * s}, out);
        gs::proto::format_command(gs::proto::HingeCommand{"lae2", s}, out);
        gs::proto::format_command(gs::proto::HingeCommand{"rae2", -s}, out);
        if (sync) gs::proto::format_command(gs::proto::SynCommand{}, out);
        a.client->send(out, timeout);
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const double simulated = sim_end - sim_start;
    nlohmann::json j{{"agents", n},           {"cycles", cycles},
                     {"active", active},      {"wall_s", wall},
                     {"sim_s", simulated},    {"cycles_per_s", cycles / wall},
                     {"real_time_factor", simulated / wall}};
    std::cout << j.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gaitswarm-sim-load: " << e.what() << "\n";
    return 1;
  }
}
