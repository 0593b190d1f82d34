#include "common/command/command_config.hpp"

#include <spdlog/fmt/fmt.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace gs::command {

using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument("objective_config." + key + ": " + what);
}

void reject_unknown(const json& obj, std::initializer_list<std::string_view> known, const std::string& where) {
  for (const auto& [key, value] : obj.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw std::invalid_argument("objective_config." + (where.empty() ? "" : where + ".") + key + ": unknown key");
}

std::string text(const json& j, const std::string& key) {
  if (!j.is_string()) bad(key, "expected a string, got " + j.dump());
  return j.get<std::string>();
}

double positive(const json& j, const std::string& key, double max) {
  if (!j.is_number() || !(j.get<double>() > 0.0 && j.get<double>() <= max))
    bad(key, fmt::format("expected a number of seconds in (0, {}], got {}", max, j.dump()));
  return j.get<double>();
}

CommandTemplate command_template(const json& j, const std::string& key) {
  CommandTemplate t;
  if (j.is_string()) {
    if (j.get<std::string>().find_first_not_of(" \t") == std::string::npos) bad(key, "empty command");
    t.parts = {j.get<std::string>()};
    return t;
  }
  if (!j.is_array() || j.empty())
    bad(key, "expected a command string or a non-empty list of arguments, got " + j.dump());
  t.shell = false;
  for (std::size_t i = 0; i < j.size(); ++i) t.parts.push_back(text(j[i], key + "[" + std::to_string(i) + "]"));
  return t;
}

bool plain(const std::string& v) {
  return !v.empty() &&
         v.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./:=+,@%-") ==
             std::string::npos;
}

std::string shell_quote(const std::string& v) {
  if (plain(v)) return v;
  std::string out = "'";
  for (char c : v) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// every placeholder with a stand-in value, to check a template at load time
Values stand_ins() {
  Values v;
  for (const auto& n : placeholder_names()) v.emplace(n, std::string(1, 'x'));
  return v;
}

void check_template(const CommandTemplate& t, const EnvLookup& env, const std::string& key) {
  (void)fill_command(t, stand_ins(), env, key);
}

std::string number_text(double v) {
  return fmt::format("{:.17g}", v);
}

// "a.b.c" in a JSON object
const json* find_key(const json& j, const std::string& key) {
  const json* at = &j;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!at->is_object() || !at->contains(part)) return nullptr;
    at = &(*at)[part];
    if (dot == std::string::npos) return at;
    start = dot + 1;
  }
}

}  // namespace

EnvLookup process_env() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (v == nullptr) return std::nullopt;
    return std::string(v);
  };
}

const std::vector<std::string>& placeholder_names() {
  static const std::vector<std::string> names = {"params", "out", "host", "port", "mport", "seed", "workdir"};
  return names;
}

std::string fill(const std::string& in, const Values& values, const EnvLookup& env, bool shell,
                 const std::string& key) {
  auto bad = [&key](const std::string&, const std::string& what) { throw std::invalid_argument(key + ": " + what); };
  std::string out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const char c = in[i];
    // braces: {{ and }} are literal, {name} a placeholder
    if ((c == '{' || c == '}') && i + 1 < in.size() && in[i + 1] == c) {
      out += c;
      ++i;
      continue;
    }
    if (c == '}')
      bad(key, "a '}' without its '{' at character " + std::to_string(i) + " (write }} for a literal brace)");
    if (c == '{') {
      const std::size_t end = in.find('}', i);
      if (end == std::string::npos) bad(key, "an unclosed '{' at character " + std::to_string(i));
      const std::string name = in.substr(i + 1, end - i - 1);
      const auto& known = placeholder_names();
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        std::string list;
        for (const auto& n : known) list += (list.empty() ? "{" : " {") + n + "}";
        bad(key, "unknown placeholder {" + name + "} (known: " + list + "; {{ and }} for literal braces)");
      }
      const auto v = values.find(name);
      if (v == values.end()) bad(key, "{" + name + "} has no value here");
      out += shell ? shell_quote(v->second) : v->second;
      i = end;
      continue;
    }
    // $NAME, ${NAME} and $$
    if (c == '$') {
      if (i + 1 < in.size() && in[i + 1] == '$') {
        out += '$';
        ++i;
        continue;
      }
      std::size_t start = i + 1;
      std::size_t end = start;
      const bool braced = start < in.size() && in[start] == '{';
      if (braced) {
        end = in.find('}', start);
        if (end == std::string::npos) bad(key, "an unclosed '${' at character " + std::to_string(i));
        ++start;
      } else {
        while (end < in.size() && (std::isalnum(static_cast<unsigned char>(in[end])) || in[end] == '_')) ++end;
      }
      std::string name = in.substr(start, end - start);
      std::optional<std::string> fallback;  // ${NAME:-DEFAULT}
      if (const auto at = name.find(":-"); braced && at != std::string::npos) {
        fallback = name.substr(at + 2);
        name.erase(at);
      }
      if (name.empty()) {
        out += '$';
        continue;
      }
      const auto v = env(name);
      if (!v && !fallback) bad(key, "$" + name + " is not set in the environment");
      out += v ? *v : *fallback;
      i = braced ? end : end - 1;
      continue;
    }
    out += c;
  }
  return out;
}

std::vector<std::string> fill_command(const CommandTemplate& t, const Values& values, const EnvLookup& env,
                                      const std::string& key) {
  if (t.shell) return {"/bin/sh", "-c", fill(t.parts.at(0), values, env, true, key)};
  std::vector<std::string> argv;
  for (std::size_t i = 0; i < t.parts.size(); ++i)
    argv.push_back(fill(t.parts[i], values, env, false, key + "[" + std::to_string(i) + "]"));
  return argv;
}

CommandConfig parse_command_config(const std::vector<std::string>& names, const json& config, const EnvLookup& env) {
  if (!config.is_object())
    throw std::invalid_argument("objective_config: expected an object for the command objective");
  reject_unknown(
      config, {"command", "workdir", "env", "time_limit_s", "params", "fitness", "sense", "server", "keep_files"}, "");
  CommandConfig c;

  // the parameters' names
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty() || names[i].find_first_of("\t\n\r") != std::string::npos)
      throw std::invalid_argument("parameters[" + std::to_string(i) +
                                  "].name: a command objective needs a name without tabs or newlines");
    if (!seen.insert(names[i]).second)
      throw std::invalid_argument("parameters[" + std::to_string(i) + "].name: '" + names[i] + "' is named twice");
  }
  c.names = names;

  // the command and where it runs
  if (!config.contains("command")) bad("command", "missing (the program that evaluates one position)");
  c.command = command_template(config["command"], "command");
  check_template(c.command, env, "objective_config.command");
  if (config.contains("workdir")) {
    c.workdir = text(config["workdir"], "workdir");
    (void)fill(c.workdir, stand_ins(), env, false, "objective_config.workdir");
  }
  if (config.contains("env")) {
    if (!config["env"].is_object()) bad("env", "expected an object of NAME: VALUE");
    for (const auto& [name, value] : config["env"].items()) {
      c.env[name] = text(value, "env." + name);
      (void)fill(c.env[name], stand_ins(), env, false, "objective_config.env." + name);
    }
  }
  if (config.contains("time_limit_s")) c.time_limit_s = positive(config["time_limit_s"], "time_limit_s", 86400.0);

  // the params file
  if (config.contains("params")) {
    const json& p = config["params"];
    if (!p.is_object()) bad("params", "expected an object");
    reject_unknown(p, {"format", "base", "file"}, "params");
    const std::string format = p.contains("format") ? text(p["format"], "params.format") : "tsv";
    if (format == "json")
      c.format = CommandConfig::Format::json;
    else if (format != "tsv")
      bad("params.format", "expected \"tsv\" or \"json\", got \"" + format + "\"");
    c.params_file = std::string(c.format == CommandConfig::Format::json ? "params.json" : "params.txt");
    if (p.contains("file")) c.params_file = text(p["file"], "params.file");
    if (c.params_file.empty() || c.params_file.find('/') != std::string::npos)
      bad("params.file", "expected a file name without folders");
    if (p.contains("base")) {
      c.base = fill(text(p["base"], "params.base"), {}, env, false, "objective_config.params.base");
      (void)read_params(c.base, c.format);
    }
  }

  // the fitness and its sense
  if (config.contains("fitness")) {
    const json& f = config["fitness"];
    if (!f.is_object()) bad("fitness", "expected an object");
    reject_unknown(f, {"from", "key"}, "fitness");
    const std::string from = f.contains("from") ? text(f["from"], "fitness.from") : "out";
    if (from == "stdout") {
      c.from = CommandConfig::From::stdout_json;
      if (!f.contains("key")) bad("fitness.key", "missing (the key of the fitness in the last JSON line of stdout)");
      c.key = text(f["key"], "fitness.key");
      if (c.key.empty()) bad("fitness.key", "empty");
    } else if (from != "out") {
      bad("fitness.from", "expected \"out\" or \"stdout\", got \"" + from + "\"");
    }
  }
  if (config.contains("sense")) {
    const std::string sense = text(config["sense"], "sense");
    if (sense == "minimised")
      c.maximised = false;
    else if (sense != "maximised")
      bad("sense", "expected \"maximised\" or \"minimised\", got \"" + sense + "\"");
  }

  // its own server
  if (config.contains("server")) {
    const json& s = config["server"];
    if (!s.is_object()) bad("server", "expected an object");
    reject_unknown(s, {"per", "program", "args", "command", "workdir", "start_timeout_s"}, "server");
    ServerConfig sc;
    const std::string per = s.contains("per") ? text(s["per"], "server.per") : "evaluation";
    if (per == "client")
      sc.per = ServerConfig::Per::client;
    else if (per != "evaluation")
      bad("server.per", "expected \"evaluation\" or \"client\", got \"" + per + "\"");
    if (s.contains("program"))
      sc.program = fill(text(s["program"], "server.program"), {}, env, false, "objective_config.server.program");
    if (s.contains("args")) {
      if (!s["args"].is_array()) bad("server.args", "expected a list of gaitswarm-sim flags");
      for (std::size_t i = 0; i < s["args"].size(); ++i)
        sc.args.push_back(text(s["args"][i], "server.args[" + std::to_string(i) + "]"));
    }
    if (s.contains("command")) {
      if (s.contains("program") || s.contains("args"))
        bad("server.command", "give either a command or program/args, not both");
      sc.command = command_template(s["command"], "server.command");
      Values ports{{"port", "1"}, {"mport", "2"}, {"host", "127.0.0.1"}, {"seed", "1"}};
      (void)fill_command(*sc.command, ports, env, "objective_config.server.command");
    }
    if (s.contains("workdir")) {
      sc.workdir = fill(text(s["workdir"], "server.workdir"), {}, env, false, "objective_config.server.workdir");
    }
    if (s.contains("start_timeout_s"))
      sc.start_timeout_s = positive(s["start_timeout_s"], "server.start_timeout_s", 600.0);
    c.server = sc;
  }
  if (config.contains("keep_files")) {
    if (!config["keep_files"].is_boolean()) bad("keep_files", "expected true or false");
    c.keep_files = config["keep_files"].get<bool>();
  }
  return c;
}

ParamEntries read_params(const std::string& path, CommandConfig::Format format) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("params file " + path + ": cannot be read");
  ParamEntries out;
  if (format == CommandConfig::Format::json) {
    const json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw std::invalid_argument("params file " + path + ": not a JSON object");
    for (const auto& [k, v] : j.items()) out.emplace_back(k, v);
    return out;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    // comments, then name and value
    for (const char* mark : {"#", "//"})
      if (const auto at = line.find(mark); at != std::string::npos) line.erase(at);
    std::istringstream fields(line);
    std::string name, value;
    if (!(fields >> name)) continue;
    if (!(fields >> value))
      throw std::invalid_argument("params file " + path + ":" + std::to_string(n) + ": '" + name + "' has no value");
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end != nullptr && *end == '\0')
      out.emplace_back(name, v);
    else
      out.emplace_back(name, value);
  }
  return out;
}

std::string format_params(const ParamEntries& base, const std::vector<std::string>& names,
                          const std::vector<double>& values, CommandConfig::Format format) {
  ParamEntries all = base;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    auto it = std::find_if(all.begin(), all.end(), [&](const auto& e) { return e.first == names[i]; });
    if (it != all.end())
      it->second = values[i];
    else
      all.emplace_back(names[i], values[i]);
  }
  if (format == CommandConfig::Format::json) {
    // NOTE: nlohmann's object sorts its keys; the file's order does not matter to a JSON reader
    json j = json::object();
    for (const auto& [k, v] : all) j[k] = v;
    return j.dump(2) + "\n";
  }
  std::string out;
  for (const auto& [k, v] : all)
    out += k + "\t" +
           (v.is_number()   ? number_text(v.get<double>())
            : v.is_string() ? v.get<std::string>()
                            : v.dump()) +
           "\n";
  return out;
}

FitnessRead read_fitness(const CommandConfig& c, const std::optional<std::string>& out_text,
                         const std::string& stdout_text) {
  auto number = [](const std::string& token, const std::string& where) -> FitnessRead {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || end == nullptr || *end != '\0')
      return {std::nullopt, "garbage", where + " holds '" + token.substr(0, 60) + "', not a number"};
    if (!std::isfinite(v)) return {std::nullopt, "not_finite", where + " holds " + token};
    return {v, "", ""};
  };
  if (c.from == CommandConfig::From::out) {
    if (!out_text) return {std::nullopt, "no_fitness", "the command wrote no {out} file"};
    std::istringstream in(*out_text);
    std::string token;
    if (!(in >> token)) return {std::nullopt, "no_fitness", "the {out} file is empty"};
    return number(token, "the {out} file");
  }
  // the last line of stdout that is a JSON object
  std::istringstream lines(stdout_text);
  std::string line;
  std::optional<json> last;
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] != '{') continue;
    json j = json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.is_object()) last = std::move(j);
  }
  if (!last) return {std::nullopt, "no_fitness", "no JSON object line on stdout"};
  const json* v = find_key(*last, c.key);
  if (v == nullptr) return {std::nullopt, "no_fitness", "the last JSON line of stdout has no key '" + c.key + "'"};
  if (v->is_null()) return {std::nullopt, "not_finite", "'" + c.key + "' is null (NaN or infinite)"};
  if (v->is_number()) {
    const double x = v->get<double>();
    if (!std::isfinite(x)) return {std::nullopt, "not_finite", "'" + c.key + "' is not finite"};
    return {x, "", ""};
  }
  if (v->is_string()) return number(v->get<std::string>(), "'" + c.key + "'");
  return {std::nullopt, "garbage", "'" + c.key + "' is " + v->dump().substr(0, 60) + ", not a number"};
}

}  // namespace gs::command
