// The run files' format versions: old records cut from the committed results/ come out in
// today's version with the numbers worked out by hand from what the old writer did (version 1
// history held a walk's -F), today's records pass unchanged, and newer or foreign ones are
// refused with a message naming the file, its version and the versions read.
#include "common/formats.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using gs::formats::FormatError;
using gs::formats::Kind;
using gs::formats::upgrade;
using nlohmann::json;

namespace {

const std::string kData = std::string(GS_TEST_DATA_DIR) + "/formats/";

std::vector<json> lines_of(const std::string& file) {
  std::ifstream in(kData + file);
  REQUIRE(in);
  std::vector<json> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(json::parse(line));
  return lines;
}

json file_of(const std::string& file) {
  std::ifstream in(kData + file);
  REQUIRE(in);
  return json::parse(in);
}

const json kHistory3 = {{"name", "gaitswarm.history"}, {"version", 3}};

}  // namespace

TEST_CASE("a version 1 walk history (results/walk_fast, the core's -F) reads as F, maximised", "[unit]") {
  // the first 3 rounds and the last (134) of results/walk_fast/history.jsonl: gbest_fitness 1.3536
  // (= -F) and gbest_F -1.3536 in round 1, then -5.155 / 5.155: the master of 2026-12-13 wrote the
  // core's value
  const auto old = lines_of("history_v1_walk.jsonl");
  REQUIRE(old.size() == 4);
  std::vector<json> h;
  for (std::size_t i = 0; i < old.size(); ++i) {
    CHECK(gs::formats::version_of(old[i], Kind::history, "history") == 1);
    h.push_back(upgrade(old[i], Kind::history, "history line " + std::to_string(i + 1)));
  }
  for (const auto& r : h) {
    CHECK(r["format"] == kHistory3);
    CHECK(r["quantity"] == "F");
    CHECK(r["sense"] == "maximised");
    CHECK(r["gbest_F"] == r["gbest_fitness"]);
    // not counted by version 1
    CHECK(r["out_of_range"].is_null());
    CHECK(r["positions"].is_null());
    CHECK(r["failed"] == 0);
    CHECK(r["wall_time"].is_null());
  }
  CHECK(h[0]["gbest_fitness"] == -1.3536263748002735);
  CHECK(h[0]["lbest_fitness"] == json::array({-5.470345416993301, -1.3536263748002735}));
  CHECK(h[1]["gbest_fitness"] == 5.154991077331481);
  CHECK(h[1]["lbest_fitness"] == json::array({5.154991077331481, 3.5625242033077753}));
  // gbest_change was previous minus best in core values in every version: 1.3536 - (-5.155)
  CHECK(h[1]["gbest_change"].get<double>() == Approx(1.3536263748002735 + 5.154991077331481).epsilon(1e-15));
  CHECK(h[1]["gbest_change"] == old[1]["gbest_change"]);
  // the rest as it was
  CHECK(h[2]["evaluations"] == 40);
  CHECK(h[2]["gbest_position"] == old[2]["gbest_position"]);
  CHECK(h[2]["seconds"] == old[2]["seconds"]);
  // converting again changes nothing
  CHECK(upgrade(h[2], Kind::history, "again") == h[2]);
}

TEST_CASE("a version 2 history (results/exp1, before failures were counted) gains failed 0 and the format", "[unit]") {
  const auto old = lines_of("history_v2_walk.jsonl");
  REQUIRE(old.size() == 2);
  CHECK(gs::formats::version_of(old[0], Kind::history, "h") == 2);
  const json h = upgrade(old[1], Kind::history, "h");
  CHECK(h["format"] == kHistory3);
  // version 2 already held F in its sense: the values stay
  CHECK(h["gbest_fitness"] == 4.468010503019389);
  CHECK(h["lbest_fitness"] == json::array({4.468010503019389}));
  CHECK(h["out_of_range"] == 37);
  CHECK(h["positions"] == 80);
  CHECK(h["failed"] == 0);
  CHECK(h["failed_total"] == 0);
  // every key of version 2 is kept, only the format, failed, failed_total and wall_time are new
  json without = h;
  for (const char* key : {"format", "failed", "failed_total", "wall_time"}) without.erase(key);
  CHECK(without == old[1]);
}

TEST_CASE("a benchmark's version 1 history keeps its f, minimised", "[unit]") {
  const json old = {{"round", 1}, {"evaluations", 400}, {"gbest_fitness", 12.5}, {"lbest_fitness", {12.5, nullptr}}};
  const json h = upgrade(old, Kind::history, "h");
  CHECK(h["quantity"] == "f");
  CHECK(h["sense"] == "minimised");
  CHECK(h["gbest_fitness"] == 12.5);
  CHECK(h["lbest_fitness"] == json::array({12.5, nullptr}));
  CHECK_FALSE(h.contains("gbest_F"));
}

TEST_CASE("best.json of version 1 (results/walk_fast) and 2 (results/exp1) read as today's", "[unit]") {
  const json v1 = file_of("best_v1_walk.json");
  const json b1 = upgrade(v1, Kind::best, "best.json");
  CHECK(gs::formats::version_of(v1, Kind::best, "b") == 1);
  CHECK(b1["format"] == json{{"name", "gaitswarm.best"}, {"version", 3}});
  // version 1 already wrote a walk's F as "fitness", with "minimised" = -F beside it
  CHECK(b1["fitness"] == 9.320728058240853);
  CHECK(b1["quantity"] == "F");
  CHECK(b1["sense"] == "maximised");
  CHECK_FALSE(b1.contains("minimised"));
  CHECK(b1["gait"] == v1["gait"]);
  CHECK(b1["position"] == v1["position"]);
  CHECK(b1["out_of_range"].is_null());
  CHECK(b1["algorithm"].is_null());

  // the same run's history, converted, ends at best.json's F (9.3207, the panel's; the view
  // showed the unconverted -9.3207): two files written apart, one number
  const auto h = lines_of("history_v1_walk.jsonl");
  CHECK(h.back()["gbest_fitness"] == -9.320728058240853);
  CHECK(upgrade(h.back(), Kind::history, "h")["gbest_fitness"] == b1["fitness"]);

  const json v2 = file_of("best_v2_walk.json");
  const json b2 = upgrade(v2, Kind::best, "best.json");
  CHECK(gs::formats::version_of(v2, Kind::best, "b") == 2);
  CHECK(b2["fitness"] == 4.617014977927848);
  CHECK(b2["out_of_range"] == 60);
  CHECK(b2["failed"] == 0);
}

TEST_CASE("a version 1 checkpoint (minimised) becomes version 3 in F, its history line too", "[unit]") {
  // as the master of 2026-12-13 wrote it for a walk: the core's -F
  const json v1 = {{"version", 1},
                   {"params", {{"type", "params"}, {"version", 1}}},
                   {"walk", true},
                   {"round", 1},
                   {"iteration", 4},
                   {"gbest", {{"round", 4}, {"position", {0.08, 0.2}}, {"fitness", -1.75}}},
                   {"best", {{"position", {0.08, 0.2}}, {"fitness", -1.75}, {"round", 1}, {"iteration", 4}}},
                   {"evaluations", {18, 19}},
                   {"seconds", 3.5},
                   {"stopped", false},
                   {"stop_reason", ""},
                   {"history_line",
                    {{"round", 1}, {"gbest_fitness", -1.75}, {"gbest_F", 1.75}, {"lbest_fitness", {-1.75, -1.5}}}}};
  const json c = upgrade(v1, Kind::checkpoint, "checkpoint.json");
  CHECK(c["format"] == json{{"name", "gaitswarm.checkpoint"}, {"version", 3}});
  CHECK_FALSE(c.contains("version"));
  CHECK(c["sense"] == "maximised");
  CHECK(c["gbest"]["fitness"] == 1.75);
  CHECK(c["best"]["fitness"] == 1.75);
  CHECK(c["history_line"]["format"] == kHistory3);
  CHECK(c["history_line"]["gbest_fitness"] == 1.75);
  CHECK(c["history_line"]["lbest_fitness"] == json::array({1.75, 1.5}));
  // the params message is the cluster protocol's, with its own version: untouched
  CHECK(c["params"] == v1["params"]);

  // version 2 held the values in the sense already
  json v2 = v1;
  v2["version"] = 2;
  v2["gbest"]["fitness"] = 1.75;
  v2["best"]["fitness"] = 1.75;
  CHECK(upgrade(v2, Kind::checkpoint, "c")["best"]["fitness"] == 1.75);
}

TEST_CASE("the trial result of before the format key is version 1, today's is 2", "[unit]") {
  const json old = {{"F", 5.5}, {"speed", 0.61}, {"fell", false}};
  const json t = upgrade(old, Kind::trial, "trial");
  CHECK(t["format"] == json{{"name", "gaitswarm.trial"}, {"version", 2}});
  json without = t;
  without.erase("format");
  CHECK(without == old);
}

TEST_CASE("today's records pass unchanged, and stamp gives the current version", "[unit]") {
  for (const Kind kind : {Kind::history, Kind::best, Kind::checkpoint, Kind::trial}) {
    json r = {{"round", 2}, {"position", json::array()}, {"F", 1.0}};
    gs::formats::stamp(r, kind);
    CHECK(r["format"]["name"] == std::string(gs::formats::name_of(kind)));
    CHECK(r["format"]["version"] == gs::formats::current_version(kind));
    CHECK(upgrade(r, kind, "r") == r);
  }
}

TEST_CASE("a newer version, another kind of record, or no record is refused, naming file and versions", "[unit]") {
  const json newer = {{"format", {{"name", "gaitswarm.history"}, {"version", 4}}}, {"round", 1}};
  CHECK_THROWS_AS(upgrade(newer, Kind::history, "run/history.jsonl line 7"), FormatError);
  CHECK_THROWS_WITH(upgrade(newer, Kind::history, "run/history.jsonl line 7"),
                    "run/history.jsonl line 7: gaitswarm.history version 4 is newer than this program reads "
                    "gaitswarm.history versions 1-3 (written by a newer gaitswarm?)");
  // an unversioned checkpoint of a version above 3 is newer too
  CHECK_THROWS_WITH(upgrade(json{{"version", 7}}, Kind::checkpoint, "c.json"),
                    Catch::Contains("c.json: gaitswarm.checkpoint version 7 is newer") && Catch::Contains("versions 1-3"));
  // best.json given where a checkpoint is read
  json best = file_of("best_v2_walk.json");
  gs::formats::stamp(best, Kind::best);
  CHECK_THROWS_WITH(upgrade(best, Kind::checkpoint, "run/checkpoint.json"),
                    "run/checkpoint.json: a gaitswarm.best record, not gaitswarm.checkpoint (this program reads "
                    "gaitswarm.checkpoint versions 1-3)");
  // no record at all
  CHECK_THROWS_WITH(upgrade(json::array({1, 2}), Kind::best, "x.json"), Catch::Contains("x.json: not a gaitswarm.best record"));
  CHECK_THROWS_WITH(upgrade(json{{"hello", 1}}, Kind::trial, "t"), Catch::Contains("not a gaitswarm.trial record"));
  CHECK_THROWS_WITH(upgrade(json{{"format", "3"}, {"round", 1}}, Kind::history, "h"),
                    Catch::Contains("\"format\" is not"));
}
