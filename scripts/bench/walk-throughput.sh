#!/usr/bin/env bash
# Walk trials per wall minute, end to end, against the headless physics limit measured in the
# same run: first `gaitswarm-sim --bench` steps N standing robots without any network and gives
# the physics' cycles per second; then one sync-mode gaitswarm-sim serves N gaitswarm-agent
# trial processes that walk K trials each, and the wall time of those trials gives the trials
# per minute. The limit is bench cycles/s x N x 60 / (cycles one trial takes).
#
#   scripts/bench/walk-throughput.sh [--agents N] [--trials K] [--gait G] [--duration S] [--settle S]
#
#   --agents N     robots walking side by side (default 2, one per core here)
#   --trials K     trials each agent walks (default 6)
#   --gait G       the gait (default configs/gaits/forward_fast.json, else "default")
#   --duration S   walking time per trial (default 10), --settle S standing time (default 1)
#   BUILD_DIR=...  where the programs are (default build/)
# Prints one summary line per figure and the ratio; the machine's load average is printed too,
# since other work on the cores lowers both figures.
set -euo pipefail
cd "$(dirname "$0")/../.."

agents=2 trials=6 duration=10 settle=1 gait=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --agents) agents=$2; shift 2 ;;
    --trials) trials=$2; shift 2 ;;
    --gait) gait=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --settle) settle=$2; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "walk-throughput.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -z $gait ]] && { [[ -f configs/gaits/forward_fast.json ]] && gait=configs/gaits/forward_fast.json || gait=default; }
bin=${BUILD_DIR:-build}
for p in sim_server/gaitswarm-sim agent/gaitswarm-agent; do
  [[ -x $bin/$p ]] || { echo "walk-throughput.sh: $bin/$p is missing (cmake --build $bin --target gaitswarm-sim gaitswarm-agent)" >&2; exit 2; }
done
out=$(mktemp -d /tmp/walk-throughput.XXXXXX)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$out"; }
trap cleanup EXIT

echo "walk-throughput: $agents agents x $trials trials of '$gait' (${duration} s walk, ${settle} s settle); load $(cut -d' ' -f1-3 /proc/loadavg)"

# ---- the headless limit: the physics alone, N robots stepped as the server steps them -------
bench=$("$bin/sim_server/gaitswarm-sim" --bench --robots "$agents" --cycles 3000 --log-level warn | grep -E "one world +cycles" | tail -n1)
bench_cps=$(sed -E 's/.*cycles +[0-9]+ +([0-9.]+) cycles\/s.*/\1/' <<<"$bench")
echo "  headless: $bench"

# ---- end to end: a sync server and N agents walking trials -----------------------------------
"$bin/sim_server/gaitswarm-sim" --sync --no-robot-collisions --sense-mypos --agent-port 0 --monitor-port 0 \
  --port-file "$out/sim.port" --log-level warn >"$out/sim.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [[ -s $out/sim.port ]] && break; sleep 0.1; done
read -r aport mport <"$out/sim.port"
t0=$(date +%s.%N)
apids=()
for ((a = 0; a < agents; ++a)); do
  "$bin/agent/gaitswarm-agent" trial --gait "$gait" --trials "$trials" --duration "$duration" --settle "$settle" \
    --json --port "$aport" --monitor-port "$mport" --log-level warn >"$out/agent$a.jsonl" 2>"$out/agent$a.err" &
  apids+=($!)
done
for p in "${apids[@]}"; do wait "$p" || true; done
t1=$(date +%s.%N)

/usr/bin/python3 - "$out" "$agents" "$t0" "$t1" "$bench_cps" <<'EOF'
import glob, json, sys
out, agents, t0, t1, bench_cps = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
rows = []
for f in glob.glob(out + "/agent*.jsonl"):
    rows += [json.loads(l) for l in open(f) if l.startswith("{")]
if not rows:
    sys.exit("walk-throughput: no trial finished (see the agents' errors)")
wall = t1 - t0
cycles = sum(r["cycles"] for r in rows) / len(rows)
per_min = len(rows) / wall * 60.0
# NOTE: the first trial of each agent also waits for its connection; it is counted in the wall time
limit = bench_cps * agents * 60.0 / cycles
falls = sum(1 for r in rows if r["fell"])
print(f"  end to end: {len(rows)} trials in {wall:.1f} s wall = {per_min:.1f} trials/min "
      f"({cycles:.0f} cycles per trial, {falls} fell)")
print(f"  headless limit: {bench_cps:.0f} cycles/s x {agents} robots x 60 / {cycles:.0f} = {limit:.1f} trials/min")
print(f"  ratio: {100.0 * per_min / limit:.0f} % of the headless limit")
EOF
