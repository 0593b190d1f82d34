// scripts/cluster/netns-cluster.sh end to end: the cluster on four network namespaces, host a's link cut
// for 10 s mid-run. The script checks the run itself; this test checks it again from the files
// the run left (history.jsonl, the logs) and that no namespace is left behind. Where network
// namespaces cannot be made (not root, no iproute2) the script exits 77 with the reason, which
// this test prints and passes on to CTest as "skipped".
#include <catch2/catch.hpp>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "tests/common/cluster_process.hpp"

using nlohmann::json;

namespace {

constexpr int kSkipped = 77;  // SKIP_RETURN_CODE in tests/master/CMakeLists.txt

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::set<std::string> namespaces() {
  const std::string dir = gs::test::fresh_dir("netns-list");
  shell("ip netns list > " + dir + "/list 2>/dev/null");
  std::istringstream in(gs::test::read_text(dir + "/list"));
  std::set<std::string> names;
  std::string name, rest;
  while (in >> name) {
    names.insert(name);
    std::getline(in, rest);
  }
  return names;
}

}  // namespace

TEST_CASE("a cluster on four namespaces loses no round when a link is down for 10 s", "[e2e][netns]") {
  const std::string dir = gs::test::fresh_dir("netns-cluster");
  const auto before = namespaces();
  const int iterations = 150;  // report rounds at t = 1, 3, ..., 149 and at 150
  const int rc = shell("BUILD_DIR=" GS_BUILD_DIR " " GS_NETNS_SCRIPT " --out " + dir + " --cut 10 --iterations " +
                       std::to_string(iterations) + " > " + dir + "/script.log 2>&1");
  const std::string log = gs::test::read_text(dir + "/script.log");
  if (rc == kSkipped) {
    std::cout << log << std::flush;  // the reason, e.g. "skipped: needs root to make network namespaces"
    std::exit(kSkipped);
  }
  INFO(log);
  REQUIRE(rc == 0);
  CHECK(log.find("cut host a's link") != std::string::npos);
  CHECK(log.find("PASS") != std::string::npos);

  // every report round once, every swarm in each, gBest never worse, one round spanning the cut
  std::vector<json> rows;
  std::istringstream in(gs::test::read_text(dir + "/history.jsonl"));
  for (std::string line; std::getline(in, line);) rows.push_back(json::parse(line));
  REQUIRE(rows.size() == 76);
  double longest = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    INFO("round " << i + 1);
    CHECK(rows[i]["round"].get<int>() == static_cast<int>(i) + 1);
    CHECK(rows[i]["iteration"].get<int>() == (i + 1 < rows.size() ? 2 * static_cast<int>(i) + 1 : iterations));
    CHECK(rows[i]["swarms_reporting"] == json::array({0, 1}));
    if (i > 0) CHECK(rows[i]["gbest_fitness"].get<double>() <= rows[i - 1]["gbest_fitness"].get<double>());
    longest = std::max(longest, rows[i]["round_seconds"].get<double>());
  }
  CHECK(longest >= 8.0);
  CHECK(rows.back()["stop"] == "iterations");
  CHECK(rows.back()["evaluations"].get<int>() > 0);

  // the swap on the cut host, and only it, ran into the master link's silence; no process logged an error
  const std::string swap0 = gs::test::read_text(dir + "/logs/swap0.log");
  const std::string swap1 = gs::test::read_text(dir + "/logs/swap1.log");
  CHECK(swap0.find("stop after round " + std::to_string(iterations)) != std::string::npos);
  CHECK(swap1.find("stop after round " + std::to_string(iterations)) != std::string::npos);
  for (const auto& e : std::filesystem::directory_iterator(dir + "/logs")) {
    INFO(e.path().filename().string());
    CHECK(gs::test::read_text(e.path().string()).find("error [") == std::string::npos);
  }

  // the namespaces it made are gone
  CHECK(namespaces() == before);
}
