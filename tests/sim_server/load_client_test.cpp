// gaitswarm-sim-load against a server that joins agents the way rcssserver3d's sync mode does:
// a world cycle runs only once every agent that has been sent a perception answered it with
// (syn); a new robot's first perception comes two world cycles after its (scene), and only
// when the world runs; agents that have no robot yet are not waited for. The load client
// drove nothing on the real server while it expected every agent's first perception before
// answering any; this emulator holds it to the same rules.
#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <nlohmann/json.hpp>
#include <poll.h>
#include <string>
#include <sys/socket.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "proto/framing.hpp"

namespace {

class SyncModeEmulator {
 public:
  SyncModeEmulator() {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    REQUIRE(::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(::listen(listen_fd_, 64) == 0);
    socklen_t len = sizeof a;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
  }
  ~SyncModeEmulator() {
    stop_ = true;
    thread_.join();
    for (auto& c : conns_) ::close(c.fd);
    ::close(listen_fd_);
  }
  [[nodiscard]] int port() const { return port_; }
  [[nodiscard]] long cycles() const { return cycle_; }

 private:
  struct Conn {
    int fd = -1;
    gs::proto::FrameDecoder decoder;
    long created = -1;    // the world cycle of its (scene); -1 before
    bool live = false;    // it was sent a perception: the world waits for its (syn)
    bool synced = false;  // it answered the last perception with (syn)
  };

  void run() {
    while (!stop_) {
      std::vector<pollfd> fds{{listen_fd_, POLLIN, 0}};
      for (auto& c : conns_) fds.push_back({c.fd, POLLIN, 0});
      ::poll(fds.data(), fds.size(), 1);
      if ((fds[0].revents & POLLIN) != 0) {
        Conn c;
        c.fd = ::accept(listen_fd_, nullptr, nullptr);
        const int one = 1;
        ::setsockopt(c.fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        conns_.push_back(std::move(c));
      }
      for (std::size_t i = 0; i + 1 < fds.size(); ++i)
        if ((fds[i + 1].revents & (POLLIN | POLLHUP)) != 0) read_from(conns_[i]);
      std::erase_if(conns_, [](const Conn& c) { return c.fd < 0; });
      bool waiting = false;
      for (const auto& c : conns_) waiting = waiting || (c.live && !c.synced);
      if (!waiting) step();
    }
  }

  void read_from(Conn& c) {
    std::array<char, 4096> buf;
    const ssize_t n = ::read(c.fd, buf.data(), buf.size());
    if (n <= 0) {
      ::close(c.fd);
      c.fd = -1;
      return;
    }
    std::string_view chunk(buf.data(), static_cast<std::size_t>(n));
    while (!chunk.empty()) {
      const auto r = c.decoder.feed(chunk);
      chunk.remove_prefix(r.consumed);
      if (r.status != gs::proto::FrameStatus::complete) continue;
      if (r.payload.find("(scene") != std::string_view::npos && c.created < 0) c.created = cycle_;
      if (r.payload.find("(syn)") != std::string_view::npos && c.live) c.synced = true;
    }
  }

  void step() {
    ++cycle_;
    char text[160];
    std::snprintf(text, sizeof text, "(time (now %.2f))(GS (t 0.00) (pm BeforeKickOff))(HJ (n hj1) (ax 0.00))",
                  0.02 * static_cast<double>(cycle_));
    const std::string frame = gs::proto::encode_frame(text);
    for (auto& c : conns_) {
      if (c.created < 0 || (!c.live && cycle_ < c.created + 2)) continue;
      c.live = true;
      c.synced = false;
      if (::write(c.fd, frame.data(), frame.size()) != static_cast<ssize_t>(frame.size())) c.live = false;
    }
  }

  int listen_fd_ = -1;
  int port_ = 0;
  std::vector<Conn> conns_;
  std::atomic<long> cycle_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// runs the load client; returns its exit status and its stdout
std::pair<int, std::string> run_load(int port, int agents, int cycles) {
  const std::string cmd = std::string(GS_SIM_LOAD_EXE) + " --port " + std::to_string(port) + " --agents " +
                          std::to_string(agents) + " --cycles " + std::to_string(cycles) +
                          " --warmup 5 --timeout-ms 5000 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  std::array<char, 512> buf;
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  return fd;
}

bool readable_within(int fd, int ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, ms) == 1;
}

}  // namespace

TEST_CASE("the emulator holds the world for an agent that has not answered, as rcssserver3d does", "[e2e]") {
  SyncModeEmulator server;
  const int first = connect_to(server.port());
  const std::string scene = gs::proto::encode_frame("(scene rsg/agent/nao/nao.rsg)");
  REQUIRE(::write(first, scene.data(), scene.size()) == static_cast<ssize_t>(scene.size()));
  REQUIRE(readable_within(first, 2000));  // its first perception, two cycles on
  const long held = server.cycles();
  // it never sends (syn): a second agent's robot is never given a perception
  const int second = connect_to(server.port());
  REQUIRE(::write(second, scene.data(), scene.size()) == static_cast<ssize_t>(scene.size()));
  CHECK_FALSE(readable_within(second, 300));
  CHECK(server.cycles() == held);
  ::close(first);
  CHECK(readable_within(second, 2000));  // the silent agent left: the world goes on
  ::close(second);
}

TEST_CASE("gaitswarm-sim-load drives 1, 11 and 22 agents on a server that joins them as rcssserver3d does", "[e2e]") {
  for (const int agents : {1, 11, 22}) {
    SyncModeEmulator server;
    const auto [status, out] = run_load(server.port(), agents, 200);
    INFO("agents " << agents << ": " << out);
    REQUIRE(status == 0);
    const auto j = nlohmann::json::parse(out.substr(out.find('{')));
    CHECK(j.at("agents") == agents);
    CHECK(j.at("cycles") == 200);
    // every measured cycle was a world cycle: 200 cycles of 0.02 s between the first and last
    CHECK(j.at("sim_s").get<double>() == Approx(199 * 0.02).margin(1e-6));
    // joining, warm-up and measurement: the world ran only as the agents answered
    CHECK(server.cycles() >= 205);
  }
}
