#!/usr/bin/env bash
# A PCLPSO cluster on four network namespaces this script makes, with one link cut mid-run.
#
#   master host   gaitswarm-master, and the bridge every host hangs on        10.77.14.1
#   host a        gaitswarm-swap 0 and the 4 clients of swarm 0                10.77.14.11
#   host b        gaitswarm-swap 1 and the 4 clients of swarm 1                10.77.14.12
#   sim host      gaitswarm-sim (sync mode; checked reachable from a and b)    10.77.14.21
#
# Each host is joined to the bridge by a veth pair; every address lives inside the namespaces
# (nothing is added to this machine's own network). The run is a benchmark objective (rastrigin,
# 10-D, 2 swarms x 4 particles, a fixed delay per evaluation), so the simulator is up but not
# used. Once a few report rounds are in history.jsonl, host a's link (the master's link to swap 0)
# is cut with `ip link set ... down` for --cut seconds and brought up again. The script then
# checks the run: the master ended with status 0, history.jsonl holds every report round once
# (1..R, the number the run's settings give), every swarm reported in every round, gBest never got
# worse, a round spanned the cut, and the final gBest equals the in-process runner's on the same
# settings (a run that loses nothing is bit identical to it). It exits 0 only then, 1 when a check
# fails, 77 (and says why) when network namespaces cannot be made here. It always removes the
# namespaces and the processes it made.
#
#   scripts/cluster/netns-cluster.sh [--out DIR] [--cut SECONDS] [--iterations N] [--delay-ms D]
#
#   --out DIR        where the run's files and every log go (default: a new folder in /tmp, kept)
#   --cut SECONDS    how long host a's link is down (default 10)
#   --iterations N   the run's iterations (default 150; report rounds every 2 of them)
#   --delay-ms D     the fixed cost of one evaluation in ms (default 60)
#   BUILD_DIR=...    where the programs are built (default build/)
# Needs root (ip netns) and a build of gaitswarm-master, -swap, -agent and -sim.
set -euo pipefail
cd "$(dirname "$0")/../.."

out="" cut=10 iterations=150 delay_ms=60
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --cut) cut=$2; shift 2 ;;
    --iterations) iterations=$2; shift 2 ;;
    --delay-ms) delay_ms=$2; shift 2 ;;
    -h|--help) sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "netns-cluster.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
build=${BUILD_DIR:-build}
for exe in master/gaitswarm-master swap/gaitswarm-swap agent/gaitswarm-agent sim_server/gaitswarm-sim; do
  [[ -x $build/$exe ]] || { echo "netns-cluster.sh: $build/$exe is not built (cmake --build $build)" >&2; exit 2; }
done
build=$(cd "$build" && pwd)
out=${out:-$(mktemp -d /tmp/gs-netns.XXXXXX)}
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
say() { echo "netns-cluster.sh: $*"; }

# ---- can namespaces be made here? ------------------------------------------------------------
skip() { say "skipped: $*"; exit 77; }
[[ $(id -u) -eq 0 ]] || skip "needs root to make network namespaces (running as uid $(id -u))"
command -v ip >/dev/null || skip "no 'ip' command (Debian package iproute2)"
probe=gsprobe$$
if ! err=$(ip netns add "$probe" 2>&1); then skip "ip netns add failed: $err"; fi
ip netns del "$probe"

# ---- the hosts -------------------------------------------------------------------------------
tag=$$
M=gs$tag-master A=gs$tag-a B=gs$tag-b S=gs$tag-sim
net=10.77.14
pids=()
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  for ns in "$M" "$A" "$B" "$S"; do ip netns del "$ns" 2>/dev/null || true; done
  exit "$rc"
}
trap cleanup EXIT
trap 'say "interrupted"; exit 130' INT TERM

for ns in "$M" "$A" "$B" "$S"; do
  ip netns add "$ns"
  ip -n "$ns" link set lo up
done
# the bridge in the master host, the master's address on it, and a veth pair to every other host
ip -n "$M" link add br0 type bridge
ip -n "$M" addr add "$net.1/24" dev br0
ip -n "$M" link set br0 up
link_host() {  # link_host NS SIDE-NAME ADDRESS
  ip -n "$M" link add "$2" type veth peer name eth0 netns "$1"
  ip -n "$M" link set "$2" master br0 up
  ip -n "$1" addr add "$3/24" dev eth0
  ip -n "$1" link set eth0 up
}
link_host "$A" ve-a "$net.11"
link_host "$B" ve-b "$net.12"
link_host "$S" ve-sim "$net.21"
say "4 namespaces: $M ($net.1, bridge br0), $A ($net.11), $B ($net.12), $S ($net.21); output in $out"

# run CMD in namespace NS, its output in logs/NAME.log
start() {
  local ns=$1 name=$2
  shift 2
  ip netns exec "$ns" "$@" >"$out/logs/$name.log" 2>&1 &
  pids+=($!)
}
wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...: until the command succeeds
  local end=$((SECONDS + $1)) what=$2
  shift 2
  until "$@" 2>/dev/null; do
    ((SECONDS < end)) || { say "FAIL: $what within the time allowed"; exit 1; }
    sleep 0.1
  done
}
reachable() { ip netns exec "$1" timeout 2 bash -c "exec 3<>/dev/tcp/$2/$3" 2>/dev/null; }

export GAITSWARM_TOKEN=${GAITSWARM_TOKEN:-netns-$(head -c 8 /dev/urandom | od -An -tx1 | tr -d ' \n')}
seed=5 dim=10 swarms=2 particles=4 period=2

start "$S" sim "$build/sim_server/gaitswarm-sim" --sync --no-robot-collisions --sense-mypos --bind "$net.21" \
  --agent-port 3100 --monitor-port 3200 --log-level warn
start "$M" master "$build/master/gaitswarm-master" --listen "$net.1:5400" --out "$out" --objective rastrigin \
  --dim $dim --swarms $swarms --particles $particles --migration-period $period --iterations "$iterations" --seed $seed
master_pid=${pids[-1]}
wait_for 10 "the master listening on $net.1:5400" reachable "$A" "$net.1" 5400
start "$A" swap0 "$build/swap/gaitswarm-swap" --master "$net.1:5400" --listen "$net.11:5401" --swarm 0
start "$B" swap1 "$build/swap/gaitswarm-swap" --master "$net.1:5400" --listen "$net.12:5401" --swarm 1
wait_for 10 "the simulator reachable from host a" reachable "$A" "$net.21" 3200
wait_for 10 "the simulator reachable from host b" reachable "$B" "$net.21" 3200
for s in 0 1; do
  ns=$A addr=$net.11
  [[ $s -eq 1 ]] && ns=$B addr=$net.12
  wait_for 10 "swap $s listening on $addr:5401" reachable "$ns" "$addr" 5401
  for ((c = 0; c < particles; ++c)); do
    start "$ns" "client-$s-$c" "$build/agent/gaitswarm-agent" client --swap "$addr:5401" --client $c \
      --objective rastrigin --eval-delay-ms "$delay_ms" --sim "$net.21:3100"
  done
done
say "master, 2 swaps, 8 clients and the simulator started; $iterations iterations, a report round every $period"

# ---- the cut ---------------------------------------------------------------------------------
lines() { [[ -f $out/history.jsonl ]] && wc -l <"$out/history.jsonl" || echo 0; }
at_least() { (($(lines) >= $1)); }
wait_for 60 "5 report rounds before the cut" at_least 5
before=$(lines)
ip -n "$M" link set ve-a down
cut_at=$(date +%s.%N)
say "cut host a's link (ve-a down) after round $before"
sleep "$cut"
during=$(lines)
ip -n "$M" link set ve-a up
say "host a's link up again after ${cut} s; rounds closed while it was down: $((during - before))"

# ---- the end of the run and the checks ---------------------------------------------------------
end=$((SECONDS + 120))
while kill -0 "$master_pid" 2>/dev/null; do
  ((SECONDS < end)) || { say "FAIL: the master did not finish within 120 s of the link coming back"; exit 1; }
  sleep 0.2
done
wait "$master_pid" && status=0 || status=$?
say "the master ended with status $status after $(lines) report rounds"
[[ $status -eq 0 ]] || { say "FAIL: the master's status is $status (see $out/logs/master.log)"; exit 1; }

reference=$("$build/master/gaitswarm-master" --in-process --objective rastrigin --dim $dim --swarms $swarms \
  --particles $particles --migration-period $period --iterations "$iterations" --evaluations 0 --seed $seed \
  --progress-seconds 0 --json)
/usr/bin/python3 - "$out/history.jsonl" "$iterations" "$period" "$swarms" "$cut" "$reference" <<'EOF'
import json, sys
path, iterations, period, swarms, cut, reference = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]), json.loads(sys.argv[6])
rows = [json.loads(l) for l in open(path) if l.strip()]
# the report rounds the settings give: t with (t + 1) % P == 0, and the last one, t = iterations
expected = [t for t in range(iterations + 1) if (t + 1) % period == 0 or t >= iterations]
problems = []
rounds = [r["round"] for r in rows]
if rounds != list(range(1, len(expected) + 1)):
    problems.append(f"rounds are not 1..{len(expected)} each once: got {len(rounds)} lines, first {rounds[:3]}, last {rounds[-3:]}")
if [r["iteration"] for r in rows] != expected[:len(rows)]:
    problems.append("the iterations of the rounds are not the report iterations")
partial = [r["round"] for r in rows if r["swarms_reporting"] != list(range(swarms))]
if partial:
    problems.append(f"rounds where a swarm did not report: {partial}")
g = [r["gbest_fitness"] for r in rows]
worse = [rows[i]["round"] for i in range(1, len(g)) if g[i] > g[i - 1]]
if worse:
    problems.append(f"gBest got worse at rounds {worse}")
longest = max(rows, key=lambda r: r["round_seconds"])
if longest["round_seconds"] < 0.8 * cut:
    problems.append(f"no round spanned the cut (longest {longest['round_seconds']:.1f} s)")
if g[-1] != reference["best_fitness"]:
    problems.append(f"final gBest {g[-1]!r} differs from the in-process runner's {reference['best_fitness']!r}")
if rows[-1].get("stop") is None:
    problems.append("the last round has no stop reason")
print(f"netns-cluster.sh: {len(rows)} report rounds (expected {len(expected)}), every swarm in every round: {not partial}, "
      f"gBest monotone: {not worse}, {g[0]:.6g} -> {g[-1]:.6g}; longest round {longest['round']} took "
      f"{longest['round_seconds']:.1f} s (the cut); in-process reference {reference['best_fitness']:.6g}: "
      f"{'equal' if g[-1] == reference['best_fitness'] else 'DIFFERENT'}")
for p in problems:
    print("netns-cluster.sh: FAIL:", p)
sys.exit(1 if problems else 0)
EOF
say "log lines about lost or reconnected links (0: TCP carried every link over the cut): $(grep -hciE 'lost|reconnect|disconnected' "$out"/logs/*.log | awk '{s += $1} END {print s + 0}')"
say "PASS"
