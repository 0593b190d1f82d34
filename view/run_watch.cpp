#include "view/run_watch.hpp"

#include "common/formats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

namespace gs::view {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// NOTE: a folder written by a running master can have a last line half written; only whole
// lines are taken, the rest waits for the next read. A cap keeps a runaway line from growing.
constexpr std::size_t kMaxLine = 4u << 20;

// the whole lines appended to `path` since `tail`; empty when nothing new (or no file)
std::vector<std::string> new_lines(const fs::path& path, std::uintmax_t& offset, std::string& partial, bool& shrank) {
  std::vector<std::string> lines;
  shrank = false;
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return lines;
  if (size < offset) {
    shrank = true;
    offset = 0;
    partial.clear();
  }
  if (size == offset) return lines;
  std::ifstream in(path, std::ios::binary);
  if (!in) return lines;
  in.seekg(static_cast<std::streamoff>(offset));
  std::string chunk(static_cast<std::size_t>(size - offset), '\0');
  in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  chunk.resize(static_cast<std::size_t>(in.gcount()));
  offset += chunk.size();
  partial += chunk;
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial.find('\n', start)) != std::string::npos; start = nl + 1)
    lines.emplace_back(partial, start, nl - start);
  partial.erase(0, start);
  if (partial.size() > kMaxLine) partial.clear();
  return lines;
}

std::optional<double> number_of(const json& j) {
  if (j.is_number()) return j.get<double>();
  return std::nullopt;
}

// the number after `key` in `line` (e.g. "F " in "...: F 1.5, speed ..."), if any
std::optional<double> number_after(const std::string& line, std::string_view key, std::size_t from) {
  const std::size_t at = line.find(key, from);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = line.c_str() + at + key.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;
  return v;
}

}  // namespace

RunWatcher::RunWatcher(fs::path dir) : dir_(std::move(dir)) {}

bool RunWatcher::poll() {
  restarted_ = false;
  bool changed = read_history();
  changed = read_best() || changed;
  changed = read_logs() || changed;
  if (changed) match_best_speed();
  return changed;
}

bool RunWatcher::read_history() {
  bool shrank = false;
  const auto lines = new_lines(dir_ / "history.jsonl", history_.offset, history_.partial, shrank);
  if (shrank) {
    state_.rounds.clear();
    state_.stop.reset();
    restarted_ = true;
  }
  for (const auto& line : lines) {
    if (line.empty()) continue;
    const json read = json::parse(line, nullptr, false);
    if (read.is_discarded() || !read.is_object() || !read.contains("round") || !read["round"].is_number_integer()) {
      ++state_.bad_lines;
      continue;
    }
    // in today's version, whatever version wrote it
    json h;
    try {
      h = formats::upgrade(read, formats::Kind::history, (dir_ / "history.jsonl").string() + " round " +
                                                             std::to_string(read["round"].get<long long>()));
    } catch (const formats::FormatError& e) {
      state_.refused = e.what();
      ++state_.bad_lines;
      continue;
    }
    RunRound r;
    r.round = h["round"].get<int>();
    r.evaluations = h.value("evaluations", std::int64_t{0});
    r.seconds = h.contains("seconds") && h["seconds"].is_number() ? h["seconds"].get<double>() : 0.0;
    // every record names its quantity and sense and holds its values in that sense; a walk
    // run's quantity is F (maximised)
    state_.walk = state_.walk || h.value("quantity", json()) == "F";
    r.gbest = number_of(h.value("gbest_fitness", json()));
    if (h.contains("lbest_fitness") && h["lbest_fitness"].is_array())
      for (const auto& f : h["lbest_fitness"]) r.lbest.push_back(number_of(f));
    state_.swarms = std::max(state_.swarms, static_cast<int>(r.lbest.size()));
    if (h.contains("stop") && h["stop"].is_string()) state_.stop = h["stop"].get<std::string>();
    // a resumed master may repeat a round: the later line stands
    while (!state_.rounds.empty() && state_.rounds.back().round >= r.round) state_.rounds.pop_back();
    state_.rounds.push_back(std::move(r));
  }
  return shrank || !lines.empty();
}

bool RunWatcher::read_best() {
  const fs::path path = dir_ / "best.json";
  std::error_code ec;
  const auto time = fs::last_write_time(path, ec);
  if (ec) return false;
  const auto size = fs::file_size(path, ec);
  if (ec || (time == best_time_ && size == best_size_)) return false;
  std::ifstream in(path);
  const json read = json::parse(in, nullptr, false);
  // best.json is replaced atomically; a file that does not parse is not a best.json
  if (read.is_discarded() || !read.is_object()) return false;
  best_time_ = time;
  best_size_ = size;
  json b;
  try {
    b = formats::upgrade(read, formats::Kind::best, path.string());
  } catch (const formats::FormatError& e) {
    state_.refused = e.what();
    return true;
  }
  BestGait g;
  if (b.contains("names") && b["names"].is_array())
    for (const auto& n : b["names"]) g.names.push_back(n.is_string() ? n.get<std::string>() : "?");
  if (b.contains("position") && b["position"].is_array())
    for (const auto& x : b["position"]) g.position.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  g.fitness = number_of(b.value("fitness", json()));
  g.round = b.value("round", 0);
  g.evaluations = b.value("evaluations", std::int64_t{0});
  if (b.contains("gait")) g.gait_json = b["gait"].dump();
  if (b.value("quantity", json()) == "F") state_.walk = true;
  state_.best = std::move(g);
  return true;
}

bool RunWatcher::read_logs() {
  const fs::path logs = dir_ / "logs";
  std::error_code ec;
  if (!fs::is_directory(logs, ec)) return false;
  bool changed = false;
  for (const auto& entry : fs::directory_iterator(logs, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("client-", 0) != 0 || entry.path().extension() != ".log") continue;
    auto it = std::find_if(state_.particles.begin(), state_.particles.end(),
                           [&](const ParticleStatus& p) { return p.log == name; });
    if (it == state_.particles.end()) {
      ParticleStatus fresh;
      fresh.log = name;
      state_.particles.push_back(std::move(fresh));
      std::sort(state_.particles.begin(), state_.particles.end(),
                [](const ParticleStatus& a, const ParticleStatus& b) { return a.log < b.log; });
      it = std::find_if(state_.particles.begin(), state_.particles.end(),
                        [&](const ParticleStatus& p) { return p.log == name; });
      changed = true;
    }
    changed = read_log(entry.path(), *it, log_tails_[name]) || changed;
  }
  return changed;
}

// the lines gaitswarm-agent client writes: "client S/C joined", "client S/C rejoined at ...",
// and per walk trial "trial N as robot SIDE UNUM: F X, speed V m/s, walked T s[, fell]"
bool RunWatcher::read_log(const fs::path& file, ParticleStatus& p, Tail& tail) {
  bool shrank = false;
  const auto lines = new_lines(file, tail.offset, tail.partial, shrank);
  bool changed = shrank;
  for (const auto& line : lines) {
    if (auto at = line.find("] client "); at != std::string::npos) {
      int s = -1, c = -1;
      char word[16] = {};
      if (std::sscanf(line.c_str() + at + 9, "%d/%d %15s", &s, &c, word) == 3 &&
          (std::string_view(word) == "joined" || std::string_view(word) == "rejoined")) {
        p.swarm = s;
        p.client = c;
        changed = true;
      }
      continue;
    }
    const std::size_t at = line.find("] trial ");
    if (at == std::string::npos) continue;
    int n = 0, unum = 0;
    char side[8] = {};
    if (std::sscanf(line.c_str() + at + 8, "%d as robot %7s %d:", &n, side, &unum) != 3) continue;
    if (std::string_view(side) != "left" && std::string_view(side) != "right") continue;
    const auto F = number_after(line, ": F ", at);
    const auto speed = number_after(line, ", speed ", at);
    p.side = side;
    p.unum = unum;
    p.trials = n;
    p.F = F;
    p.speed = speed;
    p.fell = line.find(", fell", at) != std::string::npos;
    if (F && speed && trials_.size() < 1000000) trials_.emplace_back(*F, *speed);
    changed = true;
  }
  return changed;
}

void RunWatcher::match_best_speed() {
  if (!state_.best || !state_.best->fitness || !state_.walk) return;
  // NOTE: the client logs F with 9 significant digits; best.json holds the same double in full
  const double f = *state_.best->fitness;
  for (auto it = trials_.rbegin(); it != trials_.rend(); ++it) {
    if (std::abs(it->first - f) <= 1e-8 * std::max(1.0, std::abs(f))) {
      state_.best->speed = it->second;
      return;
    }
  }
}

const ParticleStatus* RunWatcher::particle_of(const std::string& side, int unum) const {
  for (const auto& p : state_.particles)
    if (p.unum != 0 && p.unum == unum && p.side == side) return &p;
  return nullptr;
}

}  // namespace gs::view
