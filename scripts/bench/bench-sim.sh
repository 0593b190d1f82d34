#!/usr/bin/env bash
# Benchmarks gaitswarm-sim over the network with gaitswarm-sim-load (1 and 11 agents, sync mode,
# robots idle and with head and arm joints moving), the bare loopback round trip under it, and
# the headless step (gaitswarm-sim --bench), in one run, so that each figure can be read as a
# ratio. Prints one JSON line per load run, the headless figures, then a summary table with the
# real rcssserver3d's figures on this kind of machine (../shared/protocol/server-facts.md).
#   scripts/bench/bench-sim.sh [CYCLES]        (default 2000; idle runs use 10x as many)
#   BUILD_DIR=...                        where the programs are (default build/)
#   SIM_ARGS=...                         extra gaitswarm-sim flags (e.g. "--threads 1")
set -euo pipefail
cd "$(dirname "$0")/../.."
cycles=${1:-2000}
build=${BUILD_DIR:-build}
sim=$build/sim_server/gaitswarm-sim
load=$build/sim_server/gaitswarm-sim-load
[[ -x $sim && -x $load ]] || { echo "bench-sim: build first (scripts/test.sh or cmake --build $build)" >&2; exit 1; }
results=$(mktemp)
simlog=$(mktemp)
trap 'rm -f "$results" "$simlog"' EXIT

floor=$("$load" --loopback-floor --cycles $((10 * cycles)))
echo "$floor"
echo "floor $(sed -E 's/.*"round_trips_per_s":([0-9.]+).*/\1/' <<<"$floor")" >>"$results"

port=$((20000 + RANDOM % 20000))
for mode in active idle; do
  for agents in 1 11; do
    n=$cycles
    flag=--active
    [[ $mode == idle ]] && { n=$((10 * cycles)); flag=; }
    # shellcheck disable=SC2086
    "$sim" --sync --no-robot-collisions --agent-port "$port" --monitor-port $((port + 1)) --log-level info ${SIM_ARGS:-} >"$simlog" 2>&1 &
    pid=$!
    sleep 0.5
    line=$("$load" --port "$port" --agents "$agents" --cycles "$n" $flag) || { kill "$pid"; exit 1; }
    echo "$line"
    echo "$mode$agents $(sed -E 's/.*"cycles_per_s":([0-9.]+).*/\1/' <<<"$line")" >>"$results"
    kill "$pid"; wait "$pid" 2>/dev/null || true
    # the server's own split of a cycle: "per cycle: S ms in the physics step, P ms for perceptions ..."
    sed -nE "s/.*per cycle: ([0-9.]+) ms in the physics step, ([0-9.]+) ms for perceptions.*/split$mode$agents \1 \2/p" "$simlog" >>"$results"
  done
done
headless=$("$sim" --bench --robots 1 11 --cycles "$cycles")
echo "$headless"
grep -E "^robots +1 +threads 1 " <<<"$headless" | sed -E 's/.* ([0-9.]+) cycles\/s.*/head1 \1/' >>"$results"
grep -E "^robots 11 +threads 1 " <<<"$headless" | sed -E 's/.* ([0-9.]+) cycles\/s.*/head11 \1/' >>"$results"
grep -E "^robots 11 +threads [2-9][0-9]* +one world" <<<"$headless" | sed -E 's/.* ([0-9.]+) cycles\/s.*/head11n \1/' >>"$results"

# the real server's figures (server-facts.md, "Speed of the real server"): cycles per wall second
awk '
  { v[$1] = $2; w[$1] = $3 }
  END {
    real["active1"] = 2400; real["active11"] = 226; real["idle1"] = 7300; real["idle11"] = 550
    aim["active1"] = 1.1;   aim["active11"] = 2;    aim["idle1"] = 5;     aim["idle11"] = 5
    printf "\n%-22s %12s %12s %8s %6s\n", "sync mode, load client", "cycles/s", "real server", "ratio", "aim"
    split("active1 active11 idle1 idle11", keys, " ")
    for (i = 1; i <= 4; ++i) {
      k = keys[i]; a = k; sub(/[0-9]+$/, "", a); n = k; sub(/^[a-z]+/, "", n)
      printf "%-22s %12.1f %12d %7.2fx %5.1fx\n", n " agents " a, v[k], real[k], v[k] / real[k], aim[k]
    }
    printf "\nloopback round trip, nothing else: %.0f per s; 1 idle agent reaches %.0f %% of it\n", v["floor"], 100 * v["idle1"] / v["floor"]
    printf "(the loopback floor is %.2fx the real server'\''s 1-agent idle figure: no server can do better here)\n", v["floor"] / real["idle1"]
    printf "headless, one thread: 1 robot %.1f cycles/s, 11 robots %.1f (on all cores: %.1f)\n", v["head1"], v["head11"], v["head11n"]
    printf "over the network 1 active agent runs at %.0f %% of its headless speed, 11 at %.0f %% (all cores)\n", 100 * v["active1"] / v["head1"], 100 * v["active11"] / v["head11n"]
    split("active1 active11 idle1 idle11", keys, " ")
    for (i = 1; i <= 4; ++i) if (("split" keys[i]) in v)
      printf "server time per cycle, %-9s: %.3f ms physics step, %.3f ms perceptions and monitors (+%.1f %%)\n", keys[i], v["split" keys[i]], w["split" keys[i]], 100 * w["split" keys[i]] / v["split" keys[i]]
  }' "$results"
