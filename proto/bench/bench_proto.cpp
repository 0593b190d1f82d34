// gs-bench-proto: throughput of the proto library on one core. Prints messages/s and MB/s for
// (a) a real perceptor message with See into a typed Perception, (b) the same message into a
// raw SexpTree, (c) formatting an effector message of 22 hinge effectors and (syn), (d) formatting
// the typed perception of (a) back into its text (gs-bench-perception measures the server's
// whole path).
//   gs-bench-proto [CPU_SECONDS_PER_CASE]   (default 1)
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "proto/agent_messages.hpp"
#include "proto/sexp.hpp"

namespace {

// message 4 of tests/data/agent_nao.txt (server -> agent, with See, players and lines)
constexpr const char* kPerception =
    R"((time (now 354.36))(GS (sl 0) (sr 0) (t 0.00) (pm BeforeKickOff))(GYR (n torso) (rt -0.00 -0.00 0.00))(ACC (n torso) (a -0.00 0.00 0.00))(HJ (n hj1) (ax 0.00))(HJ (n hj2) (ax 0.00))(See (G2R (pol 20.00 -3.06 0.53)) (G1R (pol 20.01 3.28 0.72)) (F1R (pol 22.37 26.59 -1.28)) (F2R (pol 22.35 -26.74 -1.42)) (B (pol 5.02 -0.09 -5.93)) (P (team Probe) (id 1) (rlowerarm (pol 0.18 -35.26 -23.28)) (llowerarm (pol 0.18 35.29 -23.12))) (mypos -5.00 -0.00 0.55) (myorien -0.00) (ballpos 0.00 0.00 0.04) (L (pol 9.99 60.01 -3.16) (pol 10.02 -60.10 -3.20)) (L (pol 22.39 -26.50 -1.34) (pol 22.38 26.72 -1.48)) (L (pol 22.38 26.76 -1.33) (pol 11.55 59.90 -3.05)) (L (pol 22.38 -26.55 -1.39) (pol 11.55 -59.73 -2.67)) (L (pol 18.46 9.44 -1.67) (pol 18.47 -9.30 -1.64)) (L (pol 18.44 9.40 -1.75) (pol 20.26 8.54 -1.58)) (L (pol 18.46 -9.42 -1.35) (pol 20.22 -8.33 -1.75)) (L (pol 7.03 -0.25 -4.66) (pol 6.73 10.11 -4.78)) (L (pol 6.75 9.93 -4.71) (pol 5.95 18.72 -5.40)) (L (pol 5.96 18.59 -5.40) (pol 4.80 23.53 -6.45)) (L (pol 4.81 23.43 -6.75) (pol 3.62 18.98 -8.73)) (L (pol 3.62 19.01 -8.68) (pol 3.05 -0.01 -10.65)) (L (pol 3.05 -0.00 -10.47) (pol 3.62 -19.23 -8.71)) (L (pol 3.62 -19.04 -8.81) (pol 4.81 -23.44 -6.60)) (L (pol 4.80 -23.11 -6.58) (pol 5.95 -18.40 -5.07)) (L (pol 5.95 -18.68 -5.14) (pol 6.75 -10.31 -4.61)) (L (pol 6.73 -10.11 -4.58) (pol 7.03 -0.03 -4.47)))(HJ (n raj1) (ax 0.00))(HJ (n raj2) (ax 0.00))(HJ (n raj3) (ax -0.00))(HJ (n raj4) (ax 0.00))(HJ (n laj1) (ax 0.00))(HJ (n laj2) (ax -0.00))(HJ (n laj3) (ax -0.00))(HJ (n laj4) (ax -0.00))(HJ (n rlj1) (ax -0.00))(HJ (n rlj2) (ax -0.00))(HJ (n rlj3) (ax 0.00))(HJ (n rlj4) (ax -0.00))(HJ (n rlj5) (ax -0.00))(HJ (n rlj6) (ax -0.00))(HJ (n llj1) (ax -0.00))(HJ (n llj2) (ax 0.00))(HJ (n llj3) (ax 0.00))(HJ (n llj4) (ax -0.00))(HJ (n llj5) (ax -0.00))(HJ (n llj6) (ax 0.00)))";

// NOTE: rates are per second of this thread's CPU time, so that other processes on the machine
// do not count against the code measured.
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// runs `step` until `seconds` have passed; prints the rate of messages of `bytes` each
template <class F>
void run(const char* name, double seconds, std::size_t bytes, F&& step) {
  for (int i = 0; i < 1000; ++i) step();  // warm up
  std::size_t n = 0;
  const double start = cpu_seconds();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    for (int i = 0; i < 1000; ++i) step();
    n += 1000;
    elapsed = cpu_seconds() - start;
  }
  const double rate = static_cast<double>(n) / elapsed;
  std::printf("%-44s %10.0f msg/s %8.1f MB/s per CPU second  (%zu bytes/msg)\n", name, rate, rate * static_cast<double>(bytes) / 1e6,
              bytes);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  const std::string perception = kPerception;

  // (a) typed perception, reusing the value and the scratch tree as an agent's loop does
  gs::proto::Perception p;
  gs::proto::SexpTree scratch;
  if (auto e = gs::proto::parse_perception_into(perception, p, scratch)) {
    std::fprintf(stderr, "the benchmark message does not parse: %s\n", e->message().c_str());
    return 1;
  }
  std::size_t sink = 0;
  run("(a) perception with See -> Perception", seconds, perception.size(), [&] {
    auto e = gs::proto::parse_perception_into(perception, p, scratch);
    sink += e ? 1 : p.joints.size();
  });

  // (b) raw S-expression tree
  gs::proto::SexpTree tree;
  run("(b) perception with See -> SexpTree", seconds, perception.size(), [&] {
    auto e = gs::proto::parse_sexp_into(perception, tree);
    sink += e ? 1 : tree.node_count();
  });

  // (c) 22 hinge effectors and (syn)
  const char* names[] = {"he1",  "he2",  "lae1", "lae2", "lae3", "lae4", "rae1", "rae2", "rae3", "rae4", "lle1",
                         "lle2", "lle3", "lle4", "lle5", "lle6", "rle1", "rle2", "rle3", "rle4", "rle5", "rle6"};
  std::vector<gs::proto::Command> commands;
  for (int i = 0; i < 22; ++i) commands.emplace_back(gs::proto::HingeCommand{names[i], 0.1234 * (i - 11)});
  commands.emplace_back(gs::proto::SynCommand{});
  std::string out;
  gs::proto::format_command(commands[0], out);
  const std::size_t effector_bytes = gs::proto::format_commands(commands).size();
  run("(c) 22 hinge effectors + syn -> text", seconds, effector_bytes, [&] {
    out.clear();
    for (const auto& c : commands) gs::proto::format_command(c, out);
    sink += out.size();
  });

  // (d) the typed perception back to text, into a reused string as the server does
  std::string text;
  gs::proto::format_perception(p, text);
  if (text != perception) {
    std::fprintf(stderr, "the benchmark message does not format back to its bytes\n");
    return 1;
  }
  run("(d) Perception with See -> text", seconds, perception.size(), [&] {
    text.clear();
    gs::proto::format_perception(p, text);
    sink += text.size();
  });

  std::printf("(checksum %zu)\n", sink);
  return 0;
}
