// `gaitswarm-agent plan` as a user runs it: its defaults work with every preset gait (the
// forward step defaults to the gait's own Ds), and a walk of N steps of Ds ends N Ds ahead.
#include "agent/walk/gait_params.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

// a fresh folder for one case's files
std::string fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("gs-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// runs `gaitswarm-agent plan ARGS` with its output in `log`; returns the exit code
int plan(const std::string& args, const std::string& log) {
  const std::string command = std::string(GS_AGENT_EXE) + " plan " + args + " > " + log + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// the last row's value in the CSV column `name`
double last_value(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::vector<std::string> names, values;
  for (std::istringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  for (std::istringstream v(last); std::getline(v, line, ',');) values.push_back(line);
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
    if (names[i] == name) return std::stod(values[i]);
  throw std::runtime_error("no column " + name);
}

}  // namespace

TEST_CASE("plan's defaults work with the preset gaits: full steps of the gait's Ds", "[e2e][plan]") {
  const std::string gait = GENERATE("default", "table2");
  const std::string dir = fresh_dir("plan-" + gait);
  const int rc = plan("--gait " + gait + " --steps 4 --out " + dir + "/plan.csv", dir + "/plan.log");
  INFO(gait << ": " << read_text(dir + "/plan.log"));
  REQUIRE(rc == 0);
  const double ds = gs::agent::walk::gait_preset(gait).step_length;
  CHECK_THAT(read_text(dir + "/plan.log"), Catch::Contains("m/step (the gait's Ds"));
  // 4 steps of Ds forward and a closing step: both feet end 4 Ds ahead of the start
  const std::string csv = read_text(dir + "/plan.csv");
  CHECK(last_value(csv, "lfoot_x") == Approx(4.0 * ds).margin(1e-9));
  CHECK(last_value(csv, "rfoot_x") == Approx(4.0 * ds).margin(1e-9));
}

TEST_CASE("plan names the gait's limit when --forward exceeds it", "[e2e][plan]") {
  const std::string dir = fresh_dir("plan-too-far");
  const double ds = gs::agent::walk::GaitParams{}.step_length;
  const std::string forward = std::to_string(ds + 0.02);
  CHECK(plan("--gait default --forward " + forward + " --out " + dir + "/plan.csv", dir + "/plan.log") == 1);
  CHECK_THAT(read_text(dir + "/plan.log"), Catch::Contains("--forward") && Catch::Contains("(the gait's Ds)"));
}

TEST_CASE("plan --gait takes a best.json of any version it converts, and refuses a newer one, naming it", "[e2e][plan]") {
  const std::string dir = fresh_dir("plan-best");
  // results/walk_fast's best.json, format version 1: its gait as it was written
  const std::string old = std::string(GS_TEST_DATA_DIR) + "/formats/best_v1_walk.json";
  CHECK(plan("--gait " + old + " --steps 2 --out " + dir + "/plan.csv", dir + "/old.log") == 0);
  // a best.json of a newer master
  const std::string newer = dir + "/best.json";
  std::ofstream(newer) << R"({"format": {"name": "gaitswarm.best", "version": 9}, "position": [], "gait": {}})";
  CHECK(plan("--gait " + newer + " --steps 2 --out " + dir + "/plan2.csv", dir + "/new.log") != 0);
  CHECK_THAT(read_text(dir + "/new.log"), Catch::Contains(newer + ": gaitswarm.best version 9 is newer than this program "
                                                                  "reads gaitswarm.best versions 1-3"));
  std::filesystem::remove_all(dir);
}
