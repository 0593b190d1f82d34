#!/usr/bin/env bash
# What an attached gaitswarm-view costs gaitswarm-sim: the simulator's cycles per second under
# gaitswarm-sim-load (sync mode, robot collisions off) with
#   none     no monitor at all
#   view     gaitswarm-view and one browser reading its frames (gs-view-probe)
#   stall    gaitswarm-view and a hung browser that reads nothing (gs-view-probe --stall)
#   trainer  one plain monitor client that reads and drops (gs-view-probe --monitor): what the
#            particle clients' trainers already cost the simulator in a run
#   trainer+view  that, and the view with one browser
# The set-ups take turns, REPEATS times each, so that a busy machine weighs on all alike. Prints
# each load run's JSON line, then the medians and their ratios (view and stall to none,
# trainer+view to trainer).
# On a busy machine wall-clock figures scatter; COUNT=instructions runs the server under
# valgrind's callgrind instead and prints the instructions it executed per cycle, which repeat.
#   scripts/bench/bench-view.sh [CYCLES] [REPEATS]   (default 3000 cycles, 3 repeats)
#   AGENTS="1 11"  MODES="idle active"          the loads (agents; head and arms still or moving)
#   COUNT=instructions                          instructions per cycle (callgrind), not cycles/s
#   BUILD_DIR=...                               where the programs are (default build/)
set -euo pipefail
cd "$(dirname "$0")/../.."
case "${1:-}" in -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
cycles=${1:-3000}
repeats=${2:-3}
build=${BUILD_DIR:-build}
sim=$build/sim_server/gaitswarm-sim
load=$build/sim_server/gaitswarm-sim-load
view=$build/view/gaitswarm-view
probe=$build/view/gs-view-probe
for p in "$sim" "$load" "$view" "$probe"; do
  [[ -x $p ]] || { echo "bench-view: $p is missing (cmake --build $build --target gaitswarm-view gs-view-probe gaitswarm-sim gaitswarm-sim-load)" >&2; exit 1; }
done
work=$(mktemp -d)
pids=()
stop_all() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
trap 'stop_all; rm -rf "$work"' EXIT

wait_file() {
  for _ in $(seq 100); do [[ -s $1 ]] && return; sleep 0.05; done
  echo "bench-view: no $1 (see $work)" >&2; exit 1
}

# one load run: $1 = a set-up (above), $2 = agents, $3 = idle | active; prints cycles/s
one_run() {
  local setup=$1 agents=$2 mode=$3
  rm -f "$work"/*.port
  local prefix=()
  [[ ${COUNT:-} == instructions ]] && prefix=(valgrind --tool=callgrind --callgrind-out-file="$work/callgrind.out")
  rm -f "$work/callgrind.out"
  "${prefix[@]}" "$sim" --sync --no-robot-collisions --agent-port 0 --monitor-port 0 --port-file "$work/sim.port" \
    --log-level info >"$work/sim.log" 2>&1 &
  pids+=($!)
  wait_file "$work/sim.port"
  local agent_port monitor_port
  agent_port=$(cut -d' ' -f1 "$work/sim.port")
  monitor_port=$(cut -d' ' -f2 "$work/sim.port")
  if [[ $setup == trainer* ]]; then
    "$probe" --monitor 127.0.0.1:"$monitor_port" --seconds 3600 >"$work/trainer.log" 2>&1 &
    pids+=($!)
  fi
  if [[ $setup == view || $setup == stall || $setup == trainer+view ]]; then
    "$view" --sim 127.0.0.1:"$monitor_port" --http 127.0.0.1:0 --port-file "$work/view.port" --log-level warn \
      >"$work/view.log" 2>&1 &
    pids+=($!)
    wait_file "$work/view.port"
    local flag=""
    [[ $setup == stall ]] && flag=--stall
    "$probe" --http 127.0.0.1:"$(cat "$work/view.port")" --seconds 3600 $flag >"$work/probe.log" 2>&1 &
    pids+=($!)
  fi
  [[ $setup != none ]] && sleep 0.3
  local active=""
  [[ $mode == active ]] && active=--active
  local line
  line=$("$load" --port "$agent_port" --agents "$agents" --cycles "$cycles" $active)
  stop_all
  # the server's own split of a cycle, logged as it stops: "per cycle: S ms in the physics step,
  # P ms for perceptions and monitors"
  local split
  split=$(sed -nE 's/.*per cycle: ([0-9.]+) ms in the physics step, ([0-9.]+) ms for perceptions.*/\2/p' "$work/sim.log")
  # callgrind's total over the server's life (start-up included) per load cycle (with the warm-up's 50)
  local per_cycle=0
  if [[ -s $work/callgrind.out ]]; then
    per_cycle=$(awk -v c=$((cycles + 50)) '/^(summary|totals):/ { printf "%.0f", $2 / c; exit }' "$work/callgrind.out")
  fi
  echo "$setup $agents $mode $line perceptions+monitors ${split:-?} ms/cycle${COUNT:+, $per_cycle instructions/cycle}" >&2
  echo "$(sed -E 's/.*"cycles_per_s":([0-9.]+).*/\1/' <<<"$line") ${split:-0} $per_cycle"
}

results=$work/results
for agents in ${AGENTS:-1 11}; do
  for mode in ${MODES:-idle active}; do
    for ((r = 0; r < repeats; ++r)); do
      for setup in none view stall trainer trainer+view; do
        echo "$agents $mode $setup $(one_run "$setup" "$agents" "$mode")" >>"$results"
      done
    done
  done
done

# medians per load and set-up, and the ratios
table() {  # $1 = the column of results (4: cycles/s, 5: ms per cycle, 6: instructions per cycle), $2 = printf format
  sort -k1,1n -k2,2 -k3,3 -k"$1","$1"n "$results" | awk -v col="$1" -v fmt="$2" '
    { key = $1 " " $2; v[key, $3, ++n[key, $3]] = $col; keys[key] = 1 }
    function median(k, s,   c, i, a) { c = n[k, s]; for (i = 1; i <= c; ++i) a[i] = v[k, s, i]; return c % 2 ? a[(c + 1) / 2] : (a[c / 2] + a[c / 2 + 1]) / 2 }
    END {
      printf "%-22s %10s %10s %6s %10s %6s %10s %13s %6s\n", "sync mode, load client", "none", "view", "ratio", "stall", "ratio", "trainer", "trainer+view", "ratio"
      for (k in keys) {
        split(k, p, " ")
        none = median(k, "none"); view = median(k, "view"); stall = median(k, "stall")
        tr = median(k, "trainer"); trv = median(k, "trainer+view")
        printf "%-22s " fmt " " fmt " %5.2fx " fmt " %5.2fx " fmt "    " fmt " %5.2fx\n", p[1] " agents " p[2], none, view,
          none ? view / none : 0, stall, none ? stall / none : 0, tr, trv, tr ? trv / tr : 0
      }
    }' | sort -n
}
echo
if [[ ${COUNT:-} == instructions ]]; then
  echo "instructions the server executed per cycle, start-up included (ratio: view and stall to none, trainer+view to trainer)"
  table 6 "%10.0f"
  exit 0
fi
echo "cycles per second (ratio: view and stall to none, trainer+view to trainer)"
table 4 "%10.0f"
echo
echo "the server's own time for perceptions and monitors, ms per cycle"
table 5 "%10.3f"
