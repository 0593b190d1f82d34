// gs-view-probe: a stand-in browser for gaitswarm-view's benchmark (scripts/bench/bench-view.sh). It
// connects to the view's WebSocket and reads frames for --seconds, then prints one JSON line:
// frames and bytes received, scene frames, the robots in the last scene frame and its sequence
// number. With --stall it reads nothing (a browser that hangs) and keeps the connection open.
// With --monitor HOST:PORT it is instead a plain monitor client of the simulator that reads and
// drops every message (what the particle clients' trainers cost the simulator in a run).
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/program_options.hpp>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <thread>
#include <vector>

#include "common/net/asio.hpp"
#include "common/net/framed_session.hpp"

namespace po = boost::program_options;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

int main(int argc, char** argv) {
  po::options_description desc(
      "gs-view-probe: read gaitswarm-view's WebSocket like a browser and count what comes\n"
      "usage: gs-view-probe --http HOST:PORT [--seconds S] [--stall]\n"
      "       gs-view-probe --monitor HOST:PORT [--seconds S]\n\noptions");
  desc.add_options()("help,h", "show this help")
      ("http", po::value<std::string>(), "the view's HOST:PORT (required)")
      ("seconds", po::value<double>()->default_value(5.0), "how long to stay connected")
      ("stall", "read nothing (a hung browser; the receive buffer is made small)")
      ("monitor", po::value<std::string>(), "read a simulator's monitor port instead and drop what comes");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, desc), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    const double seconds = vm["seconds"].as<double>();
    if (!(seconds > 0.0 && seconds <= 3600.0)) throw std::invalid_argument("--seconds must be in (0, 3600]");
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    if (vm.count("monitor")) {
      // a plain monitor: read and drop, until the deadline or the server closes
      const auto [mhost, mport] = gs::net::split_host_port(vm["monitor"].as<std::string>(), "--monitor");
      boost::asio::io_context io;
      tcp::socket s(io);
      s.connect(tcp::endpoint(boost::asio::ip::make_address(mhost), mport));
      timeval tv{0, 200000};
      ::setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      std::vector<char> buf(1u << 20);
      std::uint64_t bytes = 0;
      while (std::chrono::steady_clock::now() < end) {
        boost::system::error_code ec;
        const std::size_t n = s.read_some(boost::asio::buffer(buf), ec);
        if (ec == boost::asio::error::would_block || ec == boost::asio::error::try_again) continue;
        if (ec) break;
        bytes += n;
      }
      std::cout << nlohmann::json{{"monitor_bytes", bytes}}.dump() << "\n";
      return 0;
    }
    if (!vm.count("http")) throw std::invalid_argument("--http HOST:PORT (or --monitor HOST:PORT) is required");
    const auto [host, port] = gs::net::split_host_port(vm["http"].as<std::string>(), "--http");
    const bool stall = vm.count("stall") > 0;

    boost::asio::io_context io;
    websocket::stream<tcp::socket> ws(io);
    ws.next_layer().open(tcp::v4());
    if (stall) ws.next_layer().set_option(boost::asio::socket_base::receive_buffer_size(4096));
    ws.next_layer().connect(tcp::endpoint(boost::asio::ip::make_address(host), port));
    ws.read_message_max(64u << 20);
    ws.handshake(host + ":" + std::to_string(port), "/ws");
    if (stall) {
      std::this_thread::sleep_until(end);
      std::cout << nlohmann::json{{"stalled_seconds", seconds}}.dump() << "\n";
      return 0;
    }
    // reads with a short socket timeout so the deadline is kept
    timeval tv{0, 200000};
    ::setsockopt(ws.next_layer().native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::uint64_t frames = 0, scenes = 0, bytes = 0, robots = 0, seq = 0;
    while (std::chrono::steady_clock::now() < end) {
      beast::flat_buffer buf;
      beast::error_code ec;
      ws.read(buf, ec);
      if (ec == boost::asio::error::would_block || ec == boost::asio::error::try_again || ec == beast::error::timeout)
        continue;
      if (ec) throw std::runtime_error("the view closed the WebSocket: " + ec.message());
      ++frames;
      bytes += buf.size();
      const auto f = nlohmann::json::parse(beast::buffers_to_string(buf.data()), nullptr, false);
      if (f.is_object() && f.value("type", "") == "scene") {
        ++scenes;
        robots = f["robots"].size();
        seq = f.value("seq", std::uint64_t{0});
      }
    }
    std::cout << nlohmann::json{{"seconds", seconds}, {"frames", frames}, {"scene_frames", scenes},
                                {"scene_frames_per_s", static_cast<double>(scenes) / seconds},
                                {"bytes", bytes}, {"robots", robots}, {"last_seq", seq}}
                     .dump()
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gs-view-probe: " << e.what() << "\n";
    return 1;
  }
}
