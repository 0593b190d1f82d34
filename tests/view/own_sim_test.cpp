// The view's own simulator and agent, their pure half: the agent's result line and side channel
// read into what the page shows, and the frame made of it.
#include "view/own_sim.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace gs;
using nlohmann::json;

TEST_CASE("the agent's last JSON result line gives the trial's figures", "[unit]") {
  // what `gaitswarm-agent trial --json` prints: log lines may come before, the result is last
  const std::string out =
      "warn something\n"
      R"({"F":7.25,"speed":0.8125,"walked":10.0,"fell":false,"f_dis":8.125,"diagnostics":{}})"
      "\n";
  const auto t = view::parse_trial_result(out, 3);
  REQUIRE(t);
  CHECK(t->trial == 3);
  CHECK(t->F == 7.25);
  CHECK(t->speed == 0.8125);
  CHECK(t->walked == 10.0);
  CHECK(!t->fell);
  CHECK(!view::parse_trial_result("", 1));
  CHECK(!view::parse_trial_result("{\"error\":\"lost\"}\n{not json\n", 1));
}

TEST_CASE("the side channel's plan and ticks fold into the state and its frame", "[unit]") {
  view::OwnState s;
  CHECK(view::apply_publish_line(
      s, R"({"type":"plan","trial":2,"sim_time":4.5,"steps":[{"foot":"left","x":-9.9,"y":0.05,"yaw":0.0,"land":5.4},)"
         R"({"foot":"right","x":-9.8,"y":-0.05,"yaw":0.1,"land":5.6}]})"));
  CHECK(s.plan_trial == 2);
  REQUIRE(s.plan.size() == 2);
  CHECK(s.plan[0].left);
  CHECK(!s.plan[1].left);
  CHECK(s.plan[1].yaw == 0.1);
  CHECK(*s.sim_time == 4.5);
  CHECK(view::apply_publish_line(s, R"({"type":"tick","trial":2,"sim_time":6.25,"walk_time":1.75,"step":3})"));
  CHECK(*s.sim_time == 6.25);
  CHECK(!view::apply_publish_line(s, "trial 2: F 3"));
  s.trials.push_back({1, 7.0, 0.75, 10.0, false});
  const json f = json::parse(view::own_frame(s));
  CHECK(f["type"] == "own");
  CHECK(f["sim_time"] == 6.25);
  CHECK(f["plan"]["steps"][1] == json({"right", -9.8, -0.05, 0.1, 5.6}));
  CHECK(f["trials"][0]["speed"] == 0.75);
}

TEST_CASE("the own simulator's options name what is wrong", "[unit]") {
  view::OwnSimOptions o;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("a gait file or a run folder"));
  o.gait = "/nonexistent/gait.json";
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("--gait /nonexistent/gait.json: no such file"));
  // the programs beside a build tree's view: none here
  CHECK(view::sibling_program("/nonexistent/build/view/gaitswarm-view", "sim_server", "gaitswarm-sim").empty());
  view::choose_ports(o);
  CHECK(o.agent_port != 0);
  CHECK(o.monitor_port != 0);
  CHECK(o.agent_port != o.monitor_port);
}
