#include "view/frames.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace gs::view {

using nlohmann::json;

namespace {

// a number in `format`, or null when it is not finite
void append_number(std::string& out, double v, const char* format = "%.6g") {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, format, v);
  // "-0.0000" says nothing "0.0000" does not
  if (n > 0 && buf[0] == '-' && std::strtod(buf, nullptr) == 0.0) {
    out.append(buf + 1, static_cast<std::size_t>(n - 1));
    return;
  }
  out.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

void append_string(std::string& out, const std::string& s) { out += json(s).dump(); }

json optional_number(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? json(*v) : json(nullptr);
}

json finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string hello_frame(const model::RobotModels& models, const HelloInfo& info) {
  json types = json::object();
  for (const auto& t : models.types) {
    json bodies = json::object();
    for (const auto& b : t.bodies) {
      json shape;
      switch (b.shape) {
        case model::Shape::box:
          shape = {{"shape", "box"}, {"size", {b.size.x(), b.size.y(), b.size.z()}}};
          break;
        case model::Shape::sphere:
          shape = {{"shape", "sphere"}, {"radius", b.radius}};
          break;
        case model::Shape::capsule:
          shape = {{"shape", "capsule"}, {"radius", b.radius}, {"length", b.length}};
          break;
      }
      bodies[b.name] = std::move(shape);
    }
    types[std::to_string(t.id)] = std::move(bodies);
  }
  json h = {{"type", "hello"}, {"version", 1}, {"mode", info.mode}, {"sim", info.sim}, {"models", std::move(types)}};
  h["run"] = info.run.empty() ? json(nullptr) : json(info.run);
  return h.dump();
}

std::string status_frame(const std::string& monitor, const std::string& detail, std::uint64_t messages) {
  return json{{"type", "status"}, {"monitor", monitor}, {"detail", detail}, {"messages", messages}}.dump();
}

std::string scene_frame(const SceneView& scene, std::uint64_t seq, const ParticleLookup& lookup) {
  std::string out;
  out.reserve(256 + 1200 * scene.robots.size());
  out += "{\"type\":\"scene\",\"seq\":";
  out += std::to_string(seq);
  out += ",\"time\":";
  append_number(out, scene.time, "%.3f");
  out += ",\"play_mode\":";
  append_string(out, scene.play_mode);
  out += ",\"score\":[" + std::to_string(scene.score_left) + "," + std::to_string(scene.score_right) + "]";
  out += ",\"teams\":[";
  append_string(out, scene.team_left);
  out += ",";
  append_string(out, scene.team_right);
  out += "],\"field\":{";
  const auto& f = scene.field;
  const std::pair<const char*, double> fields[] = {{"length", f.length},         {"width", f.width},
                                                   {"goal_width", f.goal_width}, {"goal_depth", f.goal_depth},
                                                   {"goal_height", f.goal_height}, {"ball_radius", f.ball_radius}};
  for (std::size_t i = 0; i < std::size(fields); ++i) {
    if (i) out += ",";
    out += "\"";
    out += fields[i].first;
    out += "\":";
    append_number(out, fields[i].second);
  }
  out += "},\"ball\":";
  if (scene.ball) {
    out += "[";
    for (std::size_t i = 0; i < 3; ++i) {
      if (i) out += ",";
      append_number(out, (*scene.ball)[i], "%.4f");
    }
    out += "]";
  } else {
    out += "null";
  }
  out += ",\"robots\":[";
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const auto& robot = scene.robots[r];
    if (r) out += ",";
    out += "{\"side\":";
    append_string(out, robot.side);
    out += ",\"team\":";
    append_string(out, robot.team);
    out += ",\"unum\":" + std::to_string(robot.unum) + ",\"type\":" + std::to_string(robot.type) + ",\"bodies\":[";
    for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
      const auto& body = robot.bodies[b];
      if (b) out += ",";
      out += "[";
      append_string(out, body.name);
      for (double v : body.pos) {
        out += ",";
        append_number(out, v, "%.4f");
      }
      for (double v : body.quat) {
        out += ",";
        append_number(out, v, "%.5f");
      }
      out += "]";
    }
    out += "]";
    if (const ParticleStatus* p = lookup ? lookup(robot.side, robot.unum) : nullptr) {
      out += ",\"particle\":{\"swarm\":" + std::to_string(p->swarm) + ",\"client\":" + std::to_string(p->client) +
             ",\"trials\":" + std::to_string(p->trials) + ",\"F\":";
      append_number(out, p->F.value_or(std::nan("")));
      out += ",\"speed\":";
      append_number(out, p->speed.value_or(std::nan("")), "%.4f");
      out += "}";
    }
    out += "}";
  }
  out += "]}";
  return out;
}

std::string run_frame(const RunState& run, const std::string& dir, std::size_t rows_from, bool reset) {
  json rows = json::array();
  for (std::size_t i = reset ? 0 : rows_from; i < run.rounds.size(); ++i) {
    const auto& r = run.rounds[i];
    json lbest = json::array();
    for (const auto& l : r.lbest) lbest.push_back(optional_number(l));
    rows.push_back({r.evaluations, optional_number(r.gbest), std::move(lbest), r.round, finite(r.seconds)});
  }
  json best = nullptr;
  if (run.best) {
    const auto& b = *run.best;
    json position = json::array();
    for (double x : b.position) position.push_back(finite(x));
    best = {{"names", b.names},  {"position", std::move(position)}, {"fitness", optional_number(b.fitness)},
            {"round", b.round},  {"evaluations", b.evaluations},     {"speed", optional_number(b.speed)}};
    best["gait"] = b.gait_json.empty() ? json(nullptr) : json::parse(b.gait_json, nullptr, false);
    if (best["gait"].is_discarded()) best["gait"] = nullptr;
  }
  json particles = json::array();
  for (const auto& p : run.particles) {
    particles.push_back({{"log", p.log},       {"swarm", p.swarm},   {"client", p.client},
                         {"side", p.side},     {"unum", p.unum},     {"trials", p.trials},
                         {"F", optional_number(p.F)}, {"speed", optional_number(p.speed)}, {"fell", p.fell}});
  }
  json out = {{"type", "run"},          {"dir", dir},     {"walk", run.walk},
              {"swarms", run.swarms},   {"reset", reset}, {"rows", std::move(rows)},
              {"best", std::move(best)}, {"particles", std::move(particles)}};
  out["stop"] = run.stop ? json(*run.stop) : json(nullptr);
  return out.dump();
}

}  // namespace gs::view
