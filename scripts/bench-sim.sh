#!/usr/bin/env bash
# Benchmarks gaitswarm-sim over the network with gaitswarm-sim-load (1 and 11 agents, sync mode,
# head and arm joints moving) and headless (gaitswarm-sim --bench), in one run, so the protocol's
# cost can be read as a ratio. Prints one JSON line per load run, then the headless figures.
#   scripts/bench-sim.sh [CYCLES]        (default 2000)
#   BUILD_DIR=...                        where the programs are (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
cycles=${1:-2000}
build=${BUILD_DIR:-build}
sim=$build/sim_server/gaitswarm-sim
load=$build/sim_server/gaitswarm-sim-load
[[ -x $sim && -x $load ]] || { echo "bench-sim: build first (scripts/test.sh or cmake --build $build)" >&2; exit 1; }

port=$((20000 + RANDOM % 20000))
for agents in 1 11; do
  "$sim" --sync --no-robot-collisions --agent-port "$port" --monitor-port $((port + 1)) --log-level warn &
  pid=$!
  trap 'kill $pid 2>/dev/null || true' EXIT
  sleep 0.5
  "$load" --port "$port" --agents "$agents" --cycles "$cycles" --active
  kill "$pid"; wait "$pid" 2>/dev/null || true
  trap - EXIT
done
"$sim" --bench --robots 1 11 --cycles "$cycles"
