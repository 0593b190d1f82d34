// A swap stops on SIGTERM (docker stop, a Swarm task replaced, Ctrl-C) also while it waits for
// its master: a master that took the connection and says nothing, or no master at all.
#include <catch2/catch.hpp>

#include <boost/asio.hpp>
#include <chrono>
#include <csignal>
#include <thread>

#include "tests/common/cluster_process.hpp"

namespace {

namespace asio = boost::asio;

// starts a swap for `master_port`, waits until it listens and has had time to call the master,
// then sends SIGTERM: returns its exit code (-1 when it was still running 5 s later) and its log
int stop_swap(const std::string& dir, unsigned short master_port, std::string& log) {
  const std::string pf = dir + "/swap.port";
  gs::test::Process p = gs::test::spawn({GS_SWAP_EXE, "--master", "127.0.0.1:" + std::to_string(master_port), "--swarm",
                                         "0", "--token", "t", "--port-file", pf},
                                        dir + "/swap.log");
  (void)gs::test::wait_port(pf);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(p.pid, SIGTERM);
  const auto t0 = std::chrono::steady_clock::now();
  const int code = gs::test::wait_exit(p, 5.0);
  log = gs::test::read_text(dir + "/swap.log");
  INFO("exited after " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s");
  return code;
}

}  // namespace

TEST_CASE("a swap waiting for a silent master stops on SIGTERM", "[e2e][cluster]") {
  const std::string dir = gs::test::fresh_dir("swap-sigterm-silent");
  asio::io_context io;
  // the kernel completes the connection; nobody ever reads or answers
  asio::ip::tcp::acceptor silent(io, {asio::ip::address_v4::loopback(), 0});
  std::string log;
  CHECK(stop_swap(dir, silent.local_endpoint().port(), log) == 1);
  CHECK_THAT(log, Catch::Contains("signal 15"));
}

TEST_CASE("a swap retrying an absent master stops on SIGTERM", "[e2e][cluster]") {
  const std::string dir = gs::test::fresh_dir("swap-sigterm-absent");
  asio::io_context io;
  unsigned short port = 0;
  {
    asio::ip::tcp::acceptor a(io, {asio::ip::address_v4::loopback(), 0});
    port = a.local_endpoint().port();
  }  // closed: connecting is refused
  std::string log;
  CHECK(stop_swap(dir, port, log) == 1);
  CHECK_THAT(log, Catch::Contains("signal 15"));
}
