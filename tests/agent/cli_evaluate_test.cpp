// `gaitswarm-agent evaluate` as a user runs it: a command-objective run config's position (the
// middle of the bounds, or a best.json's, matched by name) scored by a command whose fitness is
// worked out by hand: the sum of the params file's values.
#include <catch2/catch.hpp>

#include "tests/support/process.hpp"
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using gs::test::fresh_dir;
using gs::test::read_text;

int evaluate(const std::string& args, const std::string& log) {
  const std::string command = std::string(GS_AGENT_EXE) + " evaluate " + args + " > " + log + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// the last line of a file: evaluate --json's object
nlohmann::json last_json(const std::string& path) {
  std::istringstream in(read_text(path));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last);
}

}  // namespace

TEST_CASE("evaluate scores the middle of the bounds or a best.json's position with the config's command", "[e2e][command]") {
  const std::string dir = fresh_dir("cli-evaluate");
  // the fitness: the sum of the values in the params file (name<TAB>value lines), no server
  nlohmann::json config = {
      {"objective", "command"},
      {"parameters", {{{"name", "a"}, {"lower", 0.0}, {"upper", 2.0}}, {{"name", "b"}, {"lower", 1.0}, {"upper", 3.0}}}},
      {"objective_config",
       {{"command", "awk '{{s += $$2}} END {{print s}}' {params} > {out}"}, {"sense", "maximised"}, {"time_limit_s", 30}}}};
  std::ofstream(dir + "/run.json") << config.dump();
  // the middle: a = 1, b = 2
  REQUIRE(evaluate("--config " + dir + "/run.json --center --repeats 2 --json", dir + "/center.log") == 0);
  const nlohmann::json center = last_json(dir + "/center.log");
  CHECK(center["position"] == nlohmann::json{1.0, 2.0});
  CHECK(center["fitness"] == nlohmann::json{3.0, 3.0});
  CHECK(center["mean"] == 3.0);
  CHECK_THAT(read_text(dir + "/center.log"), Catch::Contains("evaluation 2: fitness 3"));
  // a best.json lists its names in another order: matched by name, a = 0.25, b = 2.5
  std::ofstream(dir + "/best.json") << R"({"names": ["b", "a"], "position": [2.5, 0.25]})";
  REQUIRE(evaluate("--config " + dir + "/run.json --position " + dir + "/best.json --repeats 1 --json", dir + "/best.log") == 0);
  CHECK(last_json(dir + "/best.log")["mean"] == 2.75);

  // what is wrong is named
  CHECK(evaluate("--config " + dir + "/run.json --repeats 1", dir + "/none.log") == 1);
  CHECK_THAT(read_text(dir + "/none.log"), Catch::Contains("give one of --position FILE and --center"));
  std::ofstream(dir + "/short.json") << R"({"names": ["a"], "position": [0.5]})";
  CHECK(evaluate("--config " + dir + "/run.json --position " + dir + "/short.json", dir + "/short.log") == 1);
  CHECK_THAT(read_text(dir + "/short.log"), Catch::Contains("has no value of b"));
  std::ofstream(dir + "/walk.json") << R"({"objective": "walk_forward", "parameters": [{"name": "Ds"}]})";
  CHECK(evaluate("--config " + dir + "/walk.json --center", dir + "/walk.log") == 1);
  CHECK_THAT(read_text(dir + "/walk.log"), Catch::Contains("not a command objective"));
  // a command that fails every time: each evaluation says why, the exit code says none scored
  config["objective_config"]["command"] = "exit 3";
  std::ofstream(dir + "/fail.json") << config.dump();
  CHECK(evaluate("--config " + dir + "/fail.json --center --repeats 2", dir + "/fail.log") == 2);
  CHECK_THAT(read_text(dir + "/fail.log"), Catch::Contains("evaluation 2: failed (exit)"));
}
