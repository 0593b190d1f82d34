// Reads the recordings in tests/data/ (copied from shared/protocol/transcripts): one message per
// line, "DIR<TAB>SEQ<TAB>WALL_MS<TAB>MESSAGE", comment lines starting with '#'.
#pragma once

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace gs::test {

struct Recorded {
  std::string dir;  // S2A, A2S, S2M
  int seq = 0;
  std::string message;
};

inline std::string data_path(const std::string& name) { return std::string(GS_TEST_DATA_DIR) + "/" + name; }

inline std::string read_file(const std::string& name) {
  std::ifstream in(data_path(name), std::ios::binary);
  if (!in) throw std::runtime_error("cannot open test data " + data_path(name));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// every message of `name` sent in direction `dir`, in order
inline std::vector<Recorded> read_transcript(const std::string& name, const std::string& dir) {
  std::istringstream in(read_file(name));
  std::vector<Recorded> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t');
    const auto t2 = line.find('\t', t1 + 1);
    const auto t3 = line.find('\t', t2 + 1);
    if (t3 == std::string::npos) continue;
    if (line.compare(0, t1, dir) != 0) continue;
    out.push_back({dir, std::stoi(line.substr(t1 + 1, t2 - t1 - 1)), line.substr(t3 + 1)});
  }
  if (out.empty()) throw std::runtime_error("no " + dir + " messages in " + name);
  return out;
}

// the one message of `name` with direction `dir` and sequence number `seq`
inline std::string recorded(const std::string& name, const std::string& dir, int seq) {
  for (auto& r : read_transcript(name, dir)) {
    if (r.seq == seq) return r.message;
  }
  throw std::runtime_error("no " + dir + " message " + std::to_string(seq) + " in " + name);
}

}  // namespace gs::test
