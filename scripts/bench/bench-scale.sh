#!/usr/bin/env bash
# What coordination costs at scale: a PCLPSO run of S swarms x K clients on loopback (one
# process per client, one swap per swarm, the master) on a synthetic objective of fixed cost
# (sleep:COST, common/cluster/fixed_cost.hpp), so that everything above COST per evaluation is
# the cluster's own time. Prints, per report round (P iterations) in the steady part of the run:
# the round's wall time against P x COST, the master's work time (from history.jsonl) and CPU
# time, the swaps' CPU time (from /proc), and then memory per process (RSS and PSS), file
# descriptors and threads per process, and this machine's limits for them.
#
#   scripts/bench/bench-scale.sh [--swarms S] [--clients K] [--cost 50ms] [--iterations N]
#                          [--period P] [--dim D] [--out DIR]
#
#   defaults: 32 swarms x 8 clients (256 client processes), sleep:50ms, 60 iterations, a report
#   round every 5, 30 dimensions; output (history, logs) in a new folder under /tmp, kept.
#   BUILD_DIR=...   where the programs are built (default build/)
# It starts S x K + S + 1 processes: on 2 cores, 256 clients load the machine for ~10-20 s.
set -euo pipefail
cd "$(dirname "$0")/../.."

swarms=32 clients=8 cost=50ms iterations=60 period=5 dim=30 out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --swarms) swarms=$2; shift 2 ;;
    --clients) clients=$2; shift 2 ;;
    --cost) cost=$2; shift 2 ;;
    --iterations) iterations=$2; shift 2 ;;
    --period) period=$2; shift 2 ;;
    --dim) dim=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench-scale.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
build=${BUILD_DIR:-build}
for exe in master/gaitswarm-master swap/gaitswarm-swap agent/gaitswarm-agent; do
  [[ -x $build/$exe ]] || { echo "bench-scale.sh: $build/$exe is not built (cmake --build $build)" >&2; exit 2; }
done
out=${out:-$(mktemp -d /tmp/gs-scale.XXXXXX)}
mkdir -p "$out/logs"
objective=sleep:$cost
export GAITSWARM_TOKEN=${GAITSWARM_TOKEN:-scale-$(head -c 8 /dev/urandom | od -An -tx1 | tr -d ' \n')}
say() { echo "bench-scale: $*"; }

pids=()
cleanup() {
  trap - EXIT INT TERM
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT
trap 'say "interrupted"; exit 130' INT TERM
port_of() {
  for _ in $(seq 300); do [[ -s $1 ]] && { cat "$1"; return; }; sleep 0.05; done
  say "no port in $1 (see $out/logs)" >&2
  exit 1
}

# ---- the processes ---------------------------------------------------------------------------------
# timeouts: a client waits at most client_s; generous so that a slow start is not a lost client
cat >"$out/run.json" <<EOF
{"comment": "bench-scale.sh: $swarms x $clients on $objective",
 "swarms": $swarms, "particles": $clients, "migration_period": $period, "iterations": $iterations, "seed": 1,
 "algorithm": "clpso", "variant": "code", "objective": "$objective", "dim": $dim,
 "timeouts": {"client_s": 60, "swap_s": 120, "master_s": 300}}
EOF
t0=$(date +%s.%N)
"$build/master/gaitswarm-master" --listen 127.0.0.1:0 --config "$out/run.json" --out "$out" \
  --port-file "$out/logs/master.port" --log-level warn >"$out/logs/master.log" 2>&1 &
master_pid=$!
pids+=($master_pid)
master_port=$(port_of "$out/logs/master.port")
swap_pids=()
for ((s = 0; s < swarms; ++s)); do
  "$build/swap/gaitswarm-swap" --master 127.0.0.1:"$master_port" --listen 127.0.0.1:0 --swarm "$s" \
    --port-file "$out/logs/swap$s.port" --log-level warn >"$out/logs/swap$s.log" 2>&1 &
  pids+=($!)
  swap_pids+=($!)
done
client_pids=()
for ((s = 0; s < swarms; ++s)); do
  port=$(port_of "$out/logs/swap$s.port")
  for ((c = 0; c < clients; ++c)); do
    "$build/agent/gaitswarm-agent" client --swap 127.0.0.1:"$port" --client "$c" --objective "$objective" \
      --log-level warn >"$out/logs/client-$s-$c.log" 2>&1 &
    pids+=($!)
    client_pids+=($!)
  done
done
say "$swarms swarms x $clients clients ($((swarms * clients)) client processes, $((swarms * clients + swarms + 1)) in all)," \
    "objective $objective, $dim-D, $iterations iterations, a report round every $period; started in" \
    "$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}') s; output in $out"

# ---- samples of /proc in the steady part: after round 2, and 4 rounds before the end ----------------
lines() { [[ -f $out/history.jsonl ]] && wc -l <"$out/history.jsonl" || echo 0; }
rounds=$(((iterations + 1) / period + ((iterations + 1) % period ? 1 : 0)))
# sample FILE: one line per process, read in one go: role pid utime+stime(ticks) rss_kB pss_kB fds threads
sample() {
  /usr/bin/python3 - "$1" "$master_pid" "${swap_pids[*]}" "${client_pids[*]}" <<'PY'
import os, sys
path, master, swaps, clients = sys.argv[1], sys.argv[2], sys.argv[3].split(), sys.argv[4].split()
def field(text, key):
    for line in text.splitlines():
        if line.startswith(key):
            return int(line.split()[1])
    return 0
with open(path, "w") as out:
    for role, pids in (("master", [master]), ("swap", swaps), ("client", clients)):
        for p in pids:
            try:
                stat = open(f"/proc/{p}/stat").read().rsplit(")", 1)[1].split()
                status = open(f"/proc/{p}/status").read()
                rollup = open(f"/proc/{p}/smaps_rollup").read()
                fds = len(os.listdir(f"/proc/{p}/fd"))
            except OSError:
                continue
            ticks = int(stat[11]) + int(stat[12])  # utime, stime (fields 14 and 15 of stat)
            out.write(f"{role} {p} {ticks} {field(status, 'VmRSS')} {field(rollup, 'Pss:')} {fds} {field(status, 'Threads')}\n")
PY
}
first=2 last=$((rounds - 4))
((last > first)) || { say "too few report rounds ($rounds) for a steady part; give more --iterations" >&2; exit 2; }
wait_round() {
  while (($(lines) < $1)); do
    kill -0 "$master_pid" 2>/dev/null || { say "the master ended early (see $out/logs/master.log)" >&2; exit 1; }
    sleep 0.02
  done
}
wait_round $first
sample "$out/sample1.txt"
at1=$(lines)
wait_round $last
sample "$out/sample2.txt"
at2=$(lines)
wait "$master_pid" && status=0 || status=$?
[[ $status -eq 0 ]] || { say "the master ended with status $status (see $out/logs/master.log)"; exit 1; }

# ---- the figures -----------------------------------------------------------------------------------
/usr/bin/python3 - "$out" "$at1" "$at2" "$period" "$cost" "$(getconf CLK_TCK)" <<'EOF'
import json, re, sys, os
out, at1, at2, period, cost, tck = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], int(sys.argv[6])
m = re.fullmatch(r"([0-9.]+)(us|ms|s)", cost)
cost_s = float(m.group(1)) * {"us": 1e-6, "ms": 1e-3, "s": 1.0}[m.group(2)]
rows = [json.loads(l) for l in open(os.path.join(out, "history.jsonl"))]
steady = [r for r in rows if at1 < r["round"] <= at2]
n = len(steady)
def mean(xs): return sum(xs) / len(xs) if xs else float("nan")
def pct(x, whole): return 100.0 * x / whole
round_s = mean([r["round_seconds"] for r in steady])
iters = period
work = mean([r["master_work_seconds"] for r in steady])
wait = mean([r["master_wait_seconds"] for r in steady])
fit = mean([max(f for f in r["swap_fitness_seconds"] if f is not None) for r in steady])
swap_wait = mean([mean([w for w in r["swap_wait_seconds"] if w is not None]) for r in steady])
def load(name):
    d = {}
    for line in open(os.path.join(out, name)):
        role, pid, ticks, rss, pss, fds, threads = line.split()
        d[pid] = (role, int(ticks), int(rss), int(pss), int(fds), int(threads))
    return d
a, b = load("sample1.txt"), load("sample2.txt")
def cpu_per_round(role):
    xs = [(b[p][1] - a[p][1]) / tck / n for p in b if p in a and b[p][0] == role]
    return mean(xs), max(xs) if xs else float("nan")
mc, _ = cpu_per_round("master")
sc, sc_max = cpu_per_round("swap")
cc, cc_max = cpu_per_round("client")
def stat(role, i): return [v[i] for v in b.values() if v[0] == role]
swarms = len(stat("swap", 2))
clients = len(stat("client", 2))
print(f"bench-scale: steady part: rounds {at1 + 1}..{at2} ({n} report rounds of {iters} iterations)")
print(f"bench-scale: round: {round_s * 1e3:.1f} ms wall; the objective alone {iters} x {cost_s * 1e3:g} ms = {iters * cost_s * 1e3:.0f} ms; "
      f"the slowest client's objective time {fit * 1e3:.1f} ms; coordination {(round_s - iters * cost_s) * 1e3:.1f} ms "
      f"({pct(round_s - iters * cost_s, round_s):.1f} % of the round)")
print(f"bench-scale: master: work {work * 1e3:.2f} ms per round ({pct(work, round_s):.2f} %), CPU {mc * 1e3:.2f} ms per round "
      f"({pct(mc, round_s):.2f} %); waits {wait * 1e3:.1f} ms for the {swarms} lBests")
print(f"bench-scale: swap: CPU per round {sc * 1e3:.2f} ms mean, {sc_max * 1e3:.2f} ms max ({pct(sc, round_s):.2f} % / "
      f"{pct(sc_max, round_s):.2f} % of the round); waits {swap_wait * 1e3:.1f} ms per round for its pBests")
print(f"bench-scale: client: CPU per round {cc * 1e3:.2f} ms mean, {cc_max * 1e3:.2f} ms max; all {clients} clients together "
      f"{cc * clients / round_s:.2f} cores")
ok = pct(work, round_s) <= 5.0 and pct(mc, round_s) <= 5.0 and pct(sc_max, round_s) <= 5.0
print(f"bench-scale: master and swap time per round <= 5 % of the round: {'yes' if ok else 'NO'}")
for role in ("master", "swap", "client"):
    rss, pss, fds, th = stat(role, 2), stat(role, 3), stat(role, 4), stat(role, 5)
    print(f"bench-scale: {role}: RSS {mean(rss) / 1024:.1f} MiB mean ({max(rss) / 1024:.1f} max), PSS {mean(pss) / 1024:.2f} MiB mean, "
          f"fds {min(fds)}-{max(fds)}, threads {min(th)}-{max(th)}")
print(f"bench-scale: all {len(b)} processes: RSS {sum(v[2] for v in b.values()) / 1024:.0f} MiB, PSS {sum(v[3] for v in b.values()) / 1024:.0f} MiB")
EOF
say "limits here: open files per process $(ulimit -n), processes per user $(ulimit -u), kernel threads-max" \
    "$(cat /proc/sys/kernel/threads-max), pid_max $(cat /proc/sys/kernel/pid_max), ephemeral ports" \
    "$(tr '\t' '-' </proc/sys/net/ipv4/ip_local_port_range), somaxconn $(cat /proc/sys/net/core/somaxconn)"
errors=$(cat "$out"/logs/*.log | grep -ciE '\b(error|critical)\b' || true)
say "the master's status 0; $errors error lines in the logs; $(lines) report rounds in $out/history.jsonl"
