#include "common/command/command_config.hpp"

#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace gs::command;
using nlohmann::json;

namespace {

EnvLookup fake_env() {
  return [](const std::string& name) -> std::optional<std::string> {
    if (name == "AGENT_DIR") return std::string("/opt/agent");
    return std::nullopt;
  };
}

// files of this test program, in a folder removed when it ends
struct TempDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("gs-cmdcfg-" + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() { std::filesystem::remove_all(path); }
};

std::string temp_file(const std::string& name, const std::string& text) {
  static const TempDir dir;
  const auto path = dir.path / name;
  std::ofstream(path) << text;
  return path.string();
}

// the message of the std::invalid_argument `f` throws ("" when it throws none)
template <class F>
std::string refusal(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a template takes the placeholders, literal braces and environment variables", "[unit][command]") {
  const Values v{{"params", "/tmp/e 1/params.txt"}, {"out", "/tmp/out.txt"}, {"port", "3100"}};
  CHECK(fill("run --p {params} --o {out} -P {port}", v, fake_env(), false, "k") ==
        "run --p /tmp/e 1/params.txt --o /tmp/out.txt -P 3100");
  // for /bin/sh a value with a space is quoted, a plain one is not
  CHECK(fill("run {params} {out}", v, fake_env(), true, "k") == "run '/tmp/e 1/params.txt' /tmp/out.txt");
  CHECK(fill("{{x}} $AGENT_DIR/bin ${AGENT_DIR}x $$HOME", v, fake_env(), false, "k") ==
        "{x} /opt/agent/bin /opt/agentx $HOME");
  CHECK(fill("${GS_UNSET_HERE:-/usr/lib}:${AGENT_DIR:-no}", v, fake_env(), false, "k") == "/usr/lib:/opt/agent");
  // a shell string becomes /bin/sh -c, an argument list stays one argument per entry
  CHECK(fill_command({true, {"echo {port}"}}, v, fake_env(), "k") ==
        std::vector<std::string>{"/bin/sh", "-c", "echo 3100"});
  CHECK(fill_command({false, {"prog", "{params}"}}, v, fake_env(), "k") ==
        std::vector<std::string>{"prog", "/tmp/e 1/params.txt"});
}

TEST_CASE("a template with an unknown placeholder or an unset variable is refused, naming the key", "[unit][command]") {
  const Values v{{"port", "1"}};
  const std::string unknown =
      refusal([&] { (void)fill("go {prams}", v, fake_env(), false, "objective_config.command"); });
  CHECK_THAT(unknown, Catch::Contains("objective_config.command") && Catch::Contains("unknown placeholder {prams}") &&
                          Catch::Contains("{params}"));
  CHECK_THAT(refusal([&] { (void)fill("$GS_NOT_SET_ANYWHERE/x", v, fake_env(), false, "objective_config.workdir"); }),
             Catch::Contains("objective_config.workdir") && Catch::Contains("$GS_NOT_SET_ANYWHERE is not set"));
  CHECK_THAT(refusal([&] { (void)fill("go {port", v, fake_env(), false, "k"); }), Catch::Contains("unclosed"));
  CHECK_THAT(refusal([&] { (void)fill("go {out}", v, fake_env(), false, "k"); }),
             Catch::Contains("{out} has no value"));
}

TEST_CASE("params files: tsv and json, a base merged under the particle's values, round trip", "[unit][command]") {
  const std::vector<std::string> names = {"step_size", "new_key"};
  const std::vector<double> values = {0.1 + 0.2, -1.0 / 3.0};
  SECTION("tsv (name<TAB>value, '#' and '//' comments)") {
    const std::string base = temp_file("base.txt", "# fixed\nstep_size\t5\nother_key\t7.25 // kept\n\nlabel\tfast\n");
    const ParamEntries b = read_params(base, CommandConfig::Format::tsv);
    REQUIRE(b.size() == 3);
    CHECK(b[1].first == "other_key");
    CHECK(b[1].second == 7.25);
    CHECK(b[2].second == "fast");
    const std::string text = format_params(b, names, values, CommandConfig::Format::tsv);
    CHECK(text.rfind("step_size\t0.30000000000000004\nother_key\t7.25\nlabel\tfast\nnew_key\t", 0) == 0);
    const ParamEntries back = read_params(temp_file("back.txt", text), CommandConfig::Format::tsv);
    REQUIRE(back.size() == 4);
    CHECK(back[0].second.get<double>() == values[0]);  // 17 digits: the same double
    CHECK(back[3].second.get<double>() == values[1]);
    CHECK(back[1].second == 7.25);
  }
  SECTION("json") {
    const std::string base = temp_file("base.json", R"({"step_size": 5, "gait": "fast"})");
    const std::string text =
        format_params(read_params(base, CommandConfig::Format::json), names, values, CommandConfig::Format::json);
    const json j = json::parse(text);
    CHECK(j["step_size"].get<double>() == values[0]);
    CHECK(j["new_key"].get<double>() == values[1]);
    CHECK(j["gait"] == "fast");
  }
  SECTION("a bad file") {
    CHECK_THAT(refusal([] { (void)read_params("/nonexistent/p.txt", CommandConfig::Format::tsv); }),
               Catch::Contains("cannot be read"));
    CHECK_THAT(refusal([&] { (void)read_params(temp_file("bad.txt", "lonely\n"), CommandConfig::Format::tsv); }),
               Catch::Contains("'lonely' has no value"));
  }
}

TEST_CASE("the fitness: a number in {out} or a key of the last JSON line on stdout, else why not", "[unit][command]") {
  CommandConfig out;
  CHECK(read_fitness(out, std::string("6.02\n"), "").value == 6.02);
  CHECK(read_fitness(out, std::nullopt, "").kind == "no_fitness");
  CHECK(read_fitness(out, std::string("  \n"), "").kind == "no_fitness");
  CHECK(read_fitness(out, std::string("6.0x\n"), "").kind == "garbage");
  CHECK(read_fitness(out, std::string("nan\n"), "").kind == "not_finite");
  CHECK(read_fitness(out, std::string("-inf\n"), "").kind == "not_finite");
  CommandConfig js;
  js.from = CommandConfig::From::stdout_json;
  js.key = "F";
  CHECK(read_fitness(js, std::nullopt, "hello\n{\"F\": 1}\n{\"F\": 2.5, \"speed\": 0.9}\nbye\n").value == 2.5);
  CHECK(read_fitness(js, std::nullopt, "{\"G\": 1}\n").kind == "no_fitness");
  CHECK(read_fitness(js, std::nullopt, "{\"F\": null}\n").kind == "not_finite");
  CHECK(read_fitness(js, std::nullopt, "{\"F\": [1]}\n").kind == "garbage");
  CHECK(read_fitness(js, std::nullopt, "no json\n").kind == "no_fitness");
  js.key = "terms.F";
  CHECK(read_fitness(js, std::nullopt, "{\"terms\": {\"F\": -3}}\n").value == -3.0);
}

TEST_CASE("a command objective's config is read with its defaults", "[unit][command]") {
  const json j = json::parse(R"({"command": ["$AGENT_DIR/run", "--params", "{params}", "--out", "{out}"],
    "workdir": "$AGENT_DIR", "env": {"SEED": "{seed}"}, "time_limit_s": 60,
    "params": {"format": "json"}, "fitness": {"from": "stdout", "key": "F"}, "sense": "minimised",
    "server": {"per": "client", "args": ["--sense-mypos"]}})");
  const CommandConfig c = parse_command_config({"a", "b"}, j, fake_env());
  CHECK_FALSE(c.command.shell);
  CHECK(c.command.parts.size() == 5);
  CHECK(c.workdir == "$AGENT_DIR");
  CHECK(c.env.at("SEED") == "{seed}");
  CHECK(c.time_limit_s == 60.0);
  CHECK(c.format == CommandConfig::Format::json);
  CHECK(c.params_file == "params.json");
  CHECK(c.from == CommandConfig::From::stdout_json);
  CHECK_FALSE(c.maximised);
  REQUIRE(c.server);
  CHECK(c.server->per == ServerConfig::Per::client);
  CHECK(c.server->args == std::vector<std::string>{"--sense-mypos"});
  const CommandConfig d = parse_command_config({"a"}, json::parse(R"({"command": "run {params}"})"), fake_env());
  CHECK(d.command.shell);
  CHECK(d.maximised);
  CHECK(d.from == CommandConfig::From::out);
  CHECK(d.format == CommandConfig::Format::tsv);
  CHECK_FALSE(d.server);
}

TEST_CASE("bad command configs are refused with the key named", "[unit][command]") {
  auto refused = [](const std::string& text, const std::vector<std::string>& names = {"a"}) {
    return refusal([&] { (void)parse_command_config(names, json::parse(text), fake_env()); });
  };
  CHECK_THAT(refused(R"({})"), Catch::Contains("objective_config.command: missing"));
  CHECK_THAT(refused(R"({"command": ""})"), Catch::Contains("objective_config.command: empty"));
  CHECK_THAT(refused(R"({"command": "run {param}"})"),
             Catch::Contains("objective_config.command: unknown placeholder {param}"));
  CHECK_THAT(refused(R"({"command": ["run", "{outt}"]})"),
             Catch::Contains("objective_config.command[1]: unknown placeholder"));
  CHECK_THAT(refused(R"({"command": "run", "comand": 1})"), Catch::Contains("objective_config.comand: unknown key"));
  CHECK_THAT(refused(R"({"command": "run", "workdir": "$UTAV_DIR_NOT_SET_HERE"})"),
             Catch::Contains("objective_config.workdir: $UTAV_DIR_NOT_SET_HERE is not set"));
  CHECK_THAT(refused(R"({"command": "run", "sense": "up"})"), Catch::Contains("objective_config.sense"));
  CHECK_THAT(refused(R"({"command": "run", "time_limit_s": 0})"), Catch::Contains("objective_config.time_limit_s"));
  CHECK_THAT(refused(R"({"command": "run", "params": {"format": "xml"}})"),
             Catch::Contains("objective_config.params.format"));
  CHECK_THAT(refused(R"({"command": "run", "params": {"base": "/nonexistent/base.txt"}})"),
             Catch::Contains("cannot be read"));
  CHECK_THAT(refused(R"({"command": "run", "fitness": {"from": "stdout"}})"),
             Catch::Contains("objective_config.fitness.key: missing"));
  CHECK_THAT(refused(R"({"command": "run", "server": {"per": "run"}})"),
             Catch::Contains("objective_config.server.per"));
  CHECK_THAT(refused(R"({"command": "run", "server": {"command": "srv {port} {bogus}"}})"),
             Catch::Contains("objective_config.server.command: unknown placeholder {bogus}"));
  CHECK_THAT(refused(R"({"command": "run"})", {"a", "a"}), Catch::Contains("parameters[1].name: 'a' is named twice"));
  CHECK_THAT(refused(R"({"command": "run"})", {""}), Catch::Contains("parameters[0].name"));
}
