// Bad peers of a running swap and master: a wrong token, bytes that are not a message, a message
// of the wrong type for the state. Each is refused (the link closed) with a logged reason, and
// the run that follows is the one the in-process runner gives: nothing changed.
#include "swap/swap.hpp"

#include <catch2/catch.hpp>

#include "common/net/blocking_client.hpp"
#include "proto/cluster_messages.hpp"
#include "tests/common/cluster_process.hpp"

using gs::test::ClusterRun;
using nlohmann::json;

namespace {

// sends `payload` to 127.0.0.1:port and expects the peer to close the link
bool refused(const std::string& port, const std::string& payload) {
  gs::net::BlockingClient link("127.0.0.1", static_cast<unsigned short>(std::stoi(port)), std::chrono::seconds(3));
  link.send(payload, std::chrono::seconds(3));
  try {
    (void)link.receive(std::chrono::seconds(5));
    return false;  // it answered
  } catch (const gs::net::NetError& e) {
    return e.kind() == gs::net::NetError::Kind::closed;
  }
}

std::string message(const std::string& token, gs::proto::ClusterBody body) {
  return gs::proto::to_json(gs::proto::ClusterMessage{gs::proto::kClusterProtocolVersion, token, std::move(body)});
}

}  // namespace

TEST_CASE("bad peers are refused with a logged reason and change nothing", "[e2e][cluster]") {
  ClusterRun c;
  c.dir = gs::test::fresh_dir("cluster-refuse");
  c.start_master();
  c.start_swaps();
  using namespace gs::proto;
  const std::string swap = c.swap_ports[0];
  // the swap: wrong token, not JSON, a pbest before any hello, a swap's hello
  CHECK(refused(swap, message("wrong", Hello{Role::client, 0, 1})));
  CHECK(refused(swap, "this is not a message"));
  CHECK(refused(swap, message(c.token, PBest{1, 0, {0.1, 0.2, 0.3, 0.4, 0.5}, 1.0, true, 0.0})));
  CHECK(refused(swap, message(c.token, Hello{Role::swap, 0, 0})));
  CHECK(refused(swap, message(c.token, Hello{Role::client, 0, 9})));
  // the master: a client's hello, an lbest before hello, a wrong token
  CHECK(refused(c.master_port, message(c.token, Hello{Role::client, 0, 0})));
  CHECK(refused(c.master_port, message(c.token, LBest{0, 4, {0.1, 0.2, 0.3, 0.4, 0.5}, 1.0, 10, 0.0, 0.0})));
  CHECK(refused(c.master_port, message("wrong", Hello{Role::swap, 1, 0})));

  // the run itself, unchanged
  c.start_clients();
  REQUIRE(c.wait_all(60.0) == 0);
  CHECK(c.logged_errors().empty());
  const std::string swap_log = gs::test::read_text(c.dir + "/swap0.log");
  CHECK_THAT(swap_log, Catch::Contains("wrong token"));
  CHECK_THAT(swap_log, Catch::Contains("malformed message"));
  CHECK_THAT(swap_log, Catch::Contains("expected hello, got pbest"));
  CHECK_THAT(swap_log, Catch::Contains("only clients connect to a swap"));
  CHECK_THAT(swap_log, Catch::Contains("client index 9 is not below k = 4"));
  const std::string master_log = gs::test::read_text(c.dir + "/master0.log");
  CHECK_THAT(master_log, Catch::Contains("only swaps connect to the master"));
  CHECK_THAT(master_log, Catch::Contains("expected hello, got lbest"));
  CHECK_THAT(master_log, Catch::Contains("wrong token"));

  const auto ref = c.reference();
  const json best = json::parse(gs::test::read_text(c.out() + "/best.json"));
  CHECK(best["fitness"].get<double>() == ref.best.fitness);
  CHECK(best["position"].get<std::vector<double>>() == ref.best.position);
  CHECK(best["evaluations"].get<std::int64_t>() == ref.evaluations);
}
