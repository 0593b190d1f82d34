#include "view/run_compare.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

namespace gs::view {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void flatten(const json& j, const std::string& prefix, std::map<std::string, json>& out) {
  const auto key = [&](const std::string& k) { return prefix.empty() ? k : prefix + "." + k; };
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items()) flatten(v, key(k), out);
    return;
  }
  if (j.is_array() && !j.empty()) {
    // a list of named items ("parameters": [{"name": "Ds", ...}, ...]) is keyed by name, so that
    // two configs that list the same parameters in another order compare alike
    const bool named = std::all_of(j.begin(), j.end(), [](const json& e) {
      return e.is_object() && e.contains("name") && e["name"].is_string();
    });
    std::set<std::string> names;
    if (named)
      for (const auto& e : j) names.insert(e["name"].get<std::string>());
    const bool unique = named && names.size() == j.size();
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (unique) {
        json rest = j[i];
        const std::string name = rest["name"].get<std::string>();
        rest.erase("name");
        if (rest.empty()) out[key(name)] = true;
        else flatten(rest, key(name), out);
      } else {
        flatten(j[i], key(std::to_string(i)), out);
      }
    }
    return;
  }
  out[prefix.empty() ? "(config)" : prefix] = j;
}

// two leaves alike: numbers by value, the rest by JSON equality
bool same(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
  return a == b;
}

std::optional<json> read_json(const fs::path& path, std::string& why) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    why = path.filename().string() + " does not parse as a JSON object";
    return std::nullopt;
  }
  return j;
}

// the folder's name, or its last two parts when another folder of the list has the same name
std::vector<std::string> labels_of(const std::vector<fs::path>& dirs) {
  std::vector<std::string> labels;
  for (const auto& d : dirs) {
    const fs::path p = d.has_filename() ? d : d.parent_path();
    labels.push_back(p.filename().string());
  }
  const std::vector<std::string> names = labels;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    if (std::count(names.begin(), names.end(), names[i]) < 2) continue;
    const fs::path p = dirs[i].has_filename() ? dirs[i] : dirs[i].parent_path();
    fs::path two = p.parent_path().filename();
    if (two == "runs") two = p.parent_path().parent_path().filename() / two;  // results/exp1/runs/x -> exp1/runs/x
    labels[i] = (two / p.filename()).string();
  }
  return labels;
}

json optional_number(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(nullptr); }

}  // namespace

std::map<std::string, json> flatten_config(const json& config) {
  std::map<std::string, json> out;
  flatten(config, "", out);
  return out;
}

std::vector<ConfigDifference> config_differences(const std::vector<std::optional<json>>& configs) {
  std::vector<std::map<std::string, json>> flat;
  std::set<std::string> keys;
  for (const auto& c : configs) {
    flat.push_back(c ? flatten_config(*c) : std::map<std::string, json>{});
    for (const auto& [k, v] : flat.back()) keys.insert(k);
  }
  std::vector<ConfigDifference> out;
  for (const auto& k : keys) {
    ConfigDifference d{k, {}};
    bool differs = false;
    const json* first = nullptr;
    bool first_set = false;
    for (std::size_t i = 0; i < configs.size(); ++i) {
      if (!configs[i]) {
        d.values.emplace_back(std::nullopt);
        continue;
      }
      const auto it = flat[i].find(k);
      const json* v = it == flat[i].end() ? nullptr : &it->second;
      d.values.emplace_back(v ? std::optional<json>(*v) : std::nullopt);
      // a run with a config compares; absent and present differ
      if (!first_set) {
        first = v;
        first_set = true;
      } else if ((first == nullptr) != (v == nullptr) || (first && v && !same(*first, *v))) {
        differs = true;
      }
    }
    if (differs) out.push_back(std::move(d));
  }
  return out;
}

MergedCurves merge_curves(const std::vector<Curve>& curves) {
  MergedCurves m;
  for (const auto& c : curves)
    for (const auto& p : c) m.x.push_back(p.first);
  std::sort(m.x.begin(), m.x.end());
  m.x.erase(std::unique(m.x.begin(), m.x.end()), m.x.end());
  for (const auto& c : curves) {
    std::vector<std::optional<double>> y;
    y.reserve(m.x.size());
    std::size_t k = 0;
    std::optional<double> current;
    for (double x : m.x) {
      // the curve's latest point at or before x
      while (k < c.size() && c[k].first <= x) current = c[k++].second;
      y.push_back(current);
    }
    m.y.push_back(std::move(y));
    if (!c.empty()) m.common_x = m.common_x ? std::min(*m.common_x, c.back().first) : c.back().first;
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    std::optional<double> v;
    if (m.common_x) {
      const auto at = std::upper_bound(m.x.begin(), m.x.end(), *m.common_x) - m.x.begin();
      if (at > 0) v = m.y[i][static_cast<std::size_t>(at - 1)];
    }
    m.at_common.push_back(v);
  }
  return m;
}

std::string run_problem(const fs::path& dir, const RunState& state) {
  const fs::path history = dir / "history.jsonl";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "no such folder";
  if (!fs::exists(history, ec)) return "no history.jsonl (yet)";
  // the first record says which format it is in
  std::ifstream in(history);
  std::string first;
  std::getline(in, first);
  const json h = json::parse(first, nullptr, false);
  if (!first.empty() && (h.is_discarded() || !h.is_object()))
    return "history.jsonl: its first line does not parse as JSON";
  // older formats are converted as they are read (common/formats.hpp); what cannot be, is named
  if (state.rounds.empty() && state.refused) return *state.refused;
  if (state.rounds.empty() && state.bad_lines > 0)
    return "history.jsonl: none of its " + std::to_string(state.bad_lines) + " lines could be read";
  return "";
}

RunCompare::RunCompare(const std::vector<fs::path>& dirs) {
  if (dirs.size() < 2) throw std::invalid_argument("comparing runs needs at least two --run folders");
  const auto labels = labels_of(dirs);
  for (std::size_t i = 0; i < dirs.size(); ++i) runs_.push_back(Run{RunWatcher(dirs[i]), labels[i], std::nullopt, "", ""});
}

bool RunCompare::poll() {
  bool changed = false;
  for (auto& r : runs_) {
    changed = r.watcher.poll() || changed;
    // the config: what experiment.sh keeps, else what scripts/run.sh keeps
    if (!r.config) {
      std::string why;
      for (const char* name : {"run_config.json", "input_config.json"}) {
        if ((r.config = read_json(r.watcher.dir() / name, why))) {
          r.config_file = name;
          changed = true;
          break;
        }
      }
      if (!r.config) r.config_file = why.empty() ? "no run_config.json or input_config.json" : why;
    }
    std::string problem = run_problem(r.watcher.dir(), r.watcher.state());
    if (problem != r.problem) {
      r.problem = std::move(problem);
      changed = true;
    }
  }
  return changed;
}

std::string RunCompare::frame() const {
  json runs = json::array();
  std::vector<Curve> by_evaluations, by_seconds;
  std::vector<std::optional<json>> configs;
  for (const auto& r : runs_) {
    const RunState& s = r.watcher.state();
    Curve e, t;
    json rows = json::array();
    if (r.problem.empty()) {
      for (const auto& round : s.rounds) {
        if (!round.gbest || !std::isfinite(*round.gbest)) continue;
        rows.push_back({round.evaluations, *round.gbest, round.seconds, round.round});
        e.emplace_back(static_cast<double>(round.evaluations), *round.gbest);
        t.emplace_back(round.seconds, *round.gbest);
      }
    }
    by_evaluations.push_back(std::move(e));
    by_seconds.push_back(std::move(t));
    configs.push_back(r.problem.empty() ? r.config : std::nullopt);
    json best = nullptr;
    if (r.problem.empty() && s.best) best = {{"fitness", optional_number(s.best->fitness)}, {"round", s.best->round}};
    runs.push_back({{"dir", r.watcher.dir().string()}, {"label", r.label},       {"walk", s.walk},
                    {"rows", std::move(rows)},          {"best", std::move(best)}, {"config", r.config_file}});
    runs.back()["problem"] = r.problem.empty() ? json(nullptr) : json(r.problem);
    runs.back()["stop"] = s.stop ? json(*s.stop) : json(nullptr);
  }
  json differences = json::array();
  for (const auto& d : config_differences(configs)) {
    json values = json::array();
    for (const auto& v : d.values) values.push_back(v ? *v : json("—"));
    differences.push_back({{"key", d.key}, {"values", std::move(values)}});
  }
  // gBest where every run has been: at the smallest final budget
  const auto common = [](const MergedCurves& m) {
    json values = json::array();
    for (const auto& v : m.at_common) values.push_back(optional_number(v));
    return json{{"x", optional_number(m.common_x)}, {"values", std::move(values)}};
  };
  return json{{"type", "compare"},
              {"runs", std::move(runs)},
              {"differences", std::move(differences)},
              {"at_equal", {{"evaluations", common(merge_curves(by_evaluations))}, {"seconds", common(merge_curves(by_seconds))}}}}
      .dump();
}

}  // namespace gs::view
