// The agent against a server whose clock reads like rcssserver3d's: a replay server (in this
// test) answers each agent message with the next perception of a recording of the real
// rcssserver3d 0.7.3 in free-running sync mode (tests/data/gaitswarm_fast_walk_rcss073.jsonl:
// our fast gait, `now` starting at 1366.57 and stepping 0.03 once, at s2a message 215), with
// `now` rewritten. Whatever the clock's origin and its odd steps, the agent must send the same
// commands byte for byte: it counts cycles (StateEstimator) instead of taking differences of
// `now`, which made the walk jump 10 ms at the odd step and put the origin into the last digits
// of every command.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <nlohmann/json.hpp>
#include <poll.h>
#include <regex>
#include <string>
#include <sys/socket.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "agent/runtime/session.hpp"
#include "agent/runtime/trial.hpp"
#include "agent/walk/gait_params.hpp"
#include "proto/framing.hpp"

namespace {

// the recording's perceptions, in order, and the `now` of each
struct Recording {
  std::vector<std::string> perceptions;
  std::vector<double> now;
};

Recording load_recording() {
  std::ifstream in(std::string(GS_TEST_DATA_DIR) + "/gaitswarm_fast_walk_rcss073.jsonl");
  REQUIRE(in.good());
  Recording r;
  std::string line;
  std::getline(in, line);  // how it was made
  const std::regex now_re(R"(\(time \(now ([0-9.]+)\)\))");
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["dir"] != "s2a") continue;
    const std::string text = j["text"].get<std::string>();
    std::smatch m;
    REQUIRE(std::regex_search(text, m, now_re));
    r.perceptions.push_back(text);
    r.now.push_back(std::stod(m[1].str()));
  }
  return r;
}

// one connection: every agent frame is recorded and answered with the next perception, its
// `now` replaced by clock(i); after the last one the connection is closed
std::vector<std::string> replay(const Recording& rec, const std::function<double(std::size_t)>& clock,
                                const std::function<void(unsigned short)>& run_agent) {
  const int lfd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::bind(lfd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  REQUIRE(::listen(lfd, 1) == 0);
  socklen_t len = sizeof a;
  ::getsockname(lfd, reinterpret_cast<sockaddr*>(&a), &len);
  const unsigned short port = ntohs(a.sin_port);

  std::vector<std::string> received;
  std::thread server([&] {
    pollfd p{lfd, POLLIN, 0};
    if (::poll(&p, 1, 10000) <= 0) return;
    const int fd = ::accept(lfd, nullptr, nullptr);
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    gs::proto::FrameDecoder decoder;
    std::size_t next = 0;
    char buf[65536];
    bool open = true;
    while (open && next < rec.perceptions.size()) {
      pollfd q{fd, POLLIN, 0};
      if (::poll(&q, 1, 10000) <= 0) break;
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) break;
      std::string_view chunk(buf, static_cast<std::size_t>(n));
      while (!chunk.empty() && open) {
        const auto r = decoder.feed(chunk);
        chunk.remove_prefix(r.consumed);
        if (r.status == gs::proto::FrameStatus::bad) open = false;
        if (r.status != gs::proto::FrameStatus::complete) continue;
        received.emplace_back(r.payload);
        char now[64];
        std::snprintf(now, sizeof now, "(time (now %.2f))", clock(next));
        const std::string text = std::regex_replace(rec.perceptions[next], std::regex(R"(\(time \(now [0-9.]+\)\))"),
                                                    now, std::regex_constants::format_first_only);
        const std::string frame = gs::proto::encode_frame(text);
        if (::send(fd, frame.data(), frame.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(frame.size())) open = false;
        ++next;
      }
    }
    ::close(fd);
  });
  run_agent(port);
  server.join();
  ::close(lfd);
  return received;
}

// the fast gait's trial without a trainer (beam), as the recording was made, cut short of the
// recording's end
std::vector<std::string> agent_commands(const Recording& rec, const std::function<double(std::size_t)>& clock,
                                        gs::agent::runtime::TrialResult* out = nullptr) {
  std::ifstream g(std::string(GS_GAITS_DIR) + "/issue12_forward_fast.json");
  REQUIRE(g.good());
  nlohmann::json j;
  g >> j;
  const auto gait = gs::agent::walk::gait_from_json(j.contains("gait") ? j["gait"] : j);  // a best.json
  return replay(rec, clock, [&](unsigned short port) {
    gs::agent::runtime::SessionOptions so;
    so.port = port;
    so.team = "gaitswarm";
    gs::agent::runtime::AgentSession session(so);
    gs::agent::runtime::TrialOptions to;
    to.duration = 9.0;
    const auto r = gs::agent::runtime::run_trial(session, nullptr, gait, to);
    if (out) *out = r;
    session.close();
  });
}

}  // namespace

TEST_CASE("the agent's commands do not depend on the origin or the odd steps of the server's clock",
          "[e2e][agent][clock]") {
  const Recording rec = load_recording();
  REQUIRE(rec.perceptions.size() > 600);
  // the recording itself: rcssserver3d's float clock, one step of 0.03
  int odd = 0;
  for (std::size_t i = 1; i < rec.now.size(); ++i)
    if (std::abs(rec.now[i] - rec.now[i - 1] - 0.02) > 0.005) ++odd;
  REQUIRE(odd == 1);

  gs::agent::runtime::TrialResult as_recorded;
  const auto recorded = agent_commands(rec, [&](std::size_t i) { return rec.now[i]; }, &as_recorded);
  INFO("the trial on the recording: " << as_recorded.error);
  REQUIRE(as_recorded.error.empty());
  REQUIRE(as_recorded.walked > 8.9);   // it walked the whole 9 s on the recording's perceptions
  REQUIRE(recorded.size() > 550);  // 35 cycles of joining and placing, 2 s of standing, 9 s of walking

  // the clock shifted by 1130.02 s and by 1161.57 s, as two fresh real servers started
  for (const double shift : {1130.02, 1161.57}) {
    INFO("now + " << shift);
    const auto shifted = agent_commands(rec, [&](std::size_t i) { return rec.now[i] + shift; });
    REQUIRE(shifted.size() == recorded.size());
    std::size_t first_difference = shifted.size();
    for (std::size_t i = 0; i < shifted.size() && first_difference == shifted.size(); ++i)
      if (shifted[i] != recorded[i]) first_difference = i;
    CHECK(first_difference == shifted.size());
  }
  // and an exact clock from 0 (gaitswarm-sim's default): no odd step at all
  const auto exact = agent_commands(rec, [](std::size_t i) { return 0.02 * static_cast<double>(i); });
  CHECK(exact == recorded);
}
