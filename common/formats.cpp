#include "common/formats.hpp"

namespace gs::formats {

using nlohmann::json;

namespace {

[[noreturn]] void refuse(std::string_view where, const std::string& what) {
  throw FormatError(std::string(where) + ": " + what);
}

std::string accepted(Kind kind) {
  return "this program reads " + std::string(name_of(kind)) + " versions 1-" + std::to_string(current_version(kind));
}

// a value of the swarm core's sense (minimised, -F for a walk) in the objective's: -x, null kept
json negated(const json& v) { return v.is_number() ? json(-v.get<double>()) : v; }

void name_sense(json& r, bool walk) {
  r["quantity"] = walk ? "F" : "f";
  r["sense"] = walk ? "maximised" : "minimised";
}

// ---- history.jsonl ---------------------------------------------------------------------------

// version 1 (2026-12-13): fitness values as the swarm core minimises them; a walk run's line
// also had gbest_F = -gbest_fitness; no quantity, sense, out_of_range or positions
void history_1_to_2(json& h) {
  const bool walk = h.contains("gbest_F");
  name_sense(h, walk);
  if (walk) {
    h["gbest_fitness"] = negated(h.value("gbest_fitness", json()));
    h["gbest_F"] = h["gbest_fitness"];
    if (h.contains("lbest_fitness") && h["lbest_fitness"].is_array())
      for (auto& f : h["lbest_fitness"]) f = negated(f);
  }
  // not counted then
  if (!h.contains("out_of_range")) h["out_of_range"] = nullptr;
  if (!h.contains("positions")) h["positions"] = nullptr;
}

// version 2 (2026-12-16): failed and failed_total came on 2026-12-19, wall_time on 2026-12-16;
// before them nothing failed (a failed evaluation is the command objective's) and no clock was kept
void history_2_to_3(json& h) {
  if (!h.contains("failed")) h["failed"] = 0;
  if (!h.contains("failed_total")) h["failed_total"] = 0;
  if (!h.contains("wall_time")) h["wall_time"] = nullptr;
}

// ---- best.json ----------------------------------------------------------------------------------

// version 1: a walk's fitness F (maximised) beside "minimised" (-F), a benchmark's f; no sense
void best_1_to_2(json& b) {
  const bool walk = b.contains("gait") || b.contains("minimised");
  name_sense(b, walk);
  b.erase("minimised");
  if (!b.contains("out_of_range")) b["out_of_range"] = nullptr;
}

// version 2: failed (2026-12-19) and algorithm (2026-12-19) came later
void best_2_to_3(json& b) {
  if (!b.contains("failed")) b["failed"] = 0;
  if (!b.contains("algorithm")) b["algorithm"] = nullptr;  // the run's config says (clpso or pso then)
}

// ---- checkpoint.json ----------------------------------------------------------------------------

// version 1: gbest's and best's fitness minimised (the core's -F for a walk)
void checkpoint_1_to_2(json& c) {
  const bool walk = c.value("walk", false);
  name_sense(c, walk);
  if (walk)
    for (const char* key : {"gbest", "best"})
      if (c.contains(key) && c[key].is_object() && c[key].contains("fitness"))
        c[key]["fitness"] = negated(c[key]["fitness"]);
  c["version"] = 2;
}

// version 2: "version": 2; version 3 has the format key instead, and its history line is today's
void checkpoint_2_to_3(json& c, std::string_view where) {
  c.erase("version");
  if (c.contains("history_line") && c["history_line"].is_object())
    c["history_line"] = upgrade(c["history_line"], Kind::history, std::string(where) + " (its history_line)");
}

}  // namespace

std::string_view name_of(Kind kind) {
  switch (kind) {
    case Kind::history: return "gaitswarm.history";
    case Kind::best: return "gaitswarm.best";
    case Kind::checkpoint: return "gaitswarm.checkpoint";
    case Kind::trial: return "gaitswarm.trial";
  }
  return "gaitswarm.?";
}

int current_version(Kind kind) { return kind == Kind::trial ? 2 : 3; }

json format_of(Kind kind) { return {{"name", name_of(kind)}, {"version", current_version(kind)}}; }

void stamp(json& record, Kind kind) { record["format"] = format_of(kind); }

int version_of(const json& r, Kind kind, std::string_view where) {
  const std::string name(name_of(kind));
  if (!r.is_object()) refuse(where, "not a " + name + " record (not a JSON object)");

  // the format key: this kind, a version from 1
  if (r.contains("format")) {
    const json& f = r["format"];
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("version") ||
        !f["version"].is_number_integer() || f["version"].get<int>() < 1)
      refuse(where, "its \"format\" is not {\"name\": ..., \"version\": N}: " + f.dump());
    if (f["name"] != name)
      refuse(where, "a " + f["name"].get<std::string>() + " record, not " + name + " (" + accepted(kind) + ")");
    return f["version"].get<int>();
  }

  // before the format key: what the record holds
  switch (kind) {
    case Kind::history:
      if (r.contains("round") && r["round"].is_number_integer()) return r.contains("sense") ? 2 : 1;
      break;
    case Kind::best:
      if (r.contains("position") && r["position"].is_array()) return r.contains("sense") ? 2 : 1;
      break;
    case Kind::checkpoint:
      if (r.contains("version") && r["version"].is_number_integer() && r["version"].get<int>() >= 1)
        return r["version"].get<int>();
      break;
    case Kind::trial:
      if (r.contains("F")) return 1;
      break;
  }
  refuse(where, "not a " + name + " record (no \"format\" key, and not one written before it)");
}

json upgrade(json r, Kind kind, std::string_view where) {
  const int version = version_of(r, kind, where);
  const int current = current_version(kind);
  if (version > current)
    refuse(where, std::string(name_of(kind)) + " version " + std::to_string(version) + " is newer than " + accepted(kind) +
                      " (written by a newer gaitswarm?)");
  if (version == current) return r;

  // one step at a time, from the record's version to today's
  switch (kind) {
    case Kind::history:
      if (version <= 1) history_1_to_2(r);
      history_2_to_3(r);
      break;
    case Kind::best:
      if (version <= 1) best_1_to_2(r);
      best_2_to_3(r);
      break;
    case Kind::checkpoint:
      if (version <= 1) checkpoint_1_to_2(r);
      checkpoint_2_to_3(r, where);
      break;
    case Kind::trial:
      break;  // version 1 differs only by the format key
  }
  stamp(r, kind);
  return r;
}

}  // namespace gs::formats
