#!/usr/bin/env bash
# Starts a PCLPSO cluster from a layout file (which process where, how many) and stops all it
# started on Ctrl-C. Places are "local" or ssh destinations (see configs/cluster-local.conf).
#   scripts/cluster/cluster.sh [LAYOUT]            (default configs/cluster-local.conf)
#   BUILD_DIR=...                          where the programs are (default build/)
set -euo pipefail
cd "$(dirname "$0")/../.."
layout=${1:-configs/cluster-local.conf}
[[ $layout == -h || $layout == --help ]] && { sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0; }
[[ -f $layout ]] || { echo "cluster.sh: no layout file '$layout'" >&2; exit 2; }
# shellcheck source=/dev/null
source "$layout"
build=${BUILD_DIR:-build}
export GAITSWARM_TOKEN=${TOKEN:-${GAITSWARM_TOKEN:-$(head -c 16 /dev/urandom | od -An -tx1 | tr -d ' \n')}}
mkdir -p "$OUT/logs"

place() { echo "${1%%:*}"; }
port() { echo "${1##*:}"; }
# the address others reach a place at, and the address a listener there binds
address() { [[ $1 == local ]] && echo 127.0.0.1 || echo "${1#*@}"; }
bind_of() { [[ $1 == local ]] && echo 127.0.0.1 || echo 0.0.0.0; }

pids=()
# start NAME PLACE COMMAND...: runs the command there, its output in $OUT/logs/NAME.log
start() {
  local name=$1 where=$2
  shift 2
  if [[ $where == local ]]; then
    "$@" >"$OUT/logs/$name.log" 2>&1 &
  else
    ssh -tt -o BatchMode=yes "$where" "cd $REMOTE_DIR && GAITSWARM_TOKEN=$GAITSWARM_TOKEN exec $*" \
      >"$OUT/logs/$name.log" 2>&1 &
  fi
  pids+=($!)
  echo "cluster.sh: $name on $where"
}
stop_all() {
  trap - INT TERM EXIT
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  echo "cluster.sh: stopped ${#pids[@]} processes"
}
trap 'echo; stop_all; exit 130' INT TERM
trap stop_all EXIT

bin() { [[ $1 == local ]] && echo "$build" || echo build; }

# simulators
for i in "${!SIMS[@]}"; do
  s=${SIMS[$i]} w=$(place "${SIMS[$i]}") p=$(port "${SIMS[$i]}")
  start "sim$i" "$w" "$(bin "$w")/sim_server/gaitswarm-sim" --sync --no-robot-collisions --sense-mypos \
    --bind "$(bind_of "$w")" --agent-port "$p" --monitor-port $((p + 100)) --sync-timeout-ms 10000
done
# the master, then one swap per swarm
mw=$(place "$MASTER") mp=$(port "$MASTER")
start master "$mw" "$(bin "$mw")/master/gaitswarm-master" --listen "$(bind_of "$mw"):$mp" --config "$RUN_CONFIG" \
  --out "$OUT" --swarms "${#SWAPS[@]}" --particles "$CLIENTS_PER_SWARM"
master_pid=${pids[-1]}
sleep 1
for i in "${!SWAPS[@]}"; do
  w=$(place "${SWAPS[$i]}") p=$(port "${SWAPS[$i]}")
  start "swap$i" "$w" "$(bin "$w")/swap/gaitswarm-swap" --master "$(address "$mw"):$mp" --listen "$(bind_of "$w"):$p" \
    --swarm "$i"
done
sleep 1
# clients, round-robin over their places, each with the simulator of its place
n=0
for i in "${!SWAPS[@]}"; do
  sw=$(place "${SWAPS[$i]}") sp=$(port "${SWAPS[$i]}")
  for ((c = 0; c < CLIENTS_PER_SWARM; ++c)); do
    w=${CLIENT_PLACES[$((n % ${#CLIENT_PLACES[@]}))]}
    sim=${SIMS[0]}
    for s in "${SIMS[@]}"; do [[ $(place "$s") == "$w" ]] && sim=$s; done
    sa=$(address "$(place "$sim")") spo=$(port "$sim")
    [[ $(place "$sim") == "$w" ]] && sa=127.0.0.1
    start "client-$i-$c" "$w" "$(bin "$w")/agent/gaitswarm-agent" client --swap "$(address "$sw"):$sp" --client "$c" \
      --sim "$sa:$spo" --monitor-port $((spo + 100))
    n=$((n + 1))
  done
done

echo "cluster.sh: ${#pids[@]} processes; the master logs to $OUT/logs/master.log (Ctrl-C stops all)"
tail -n +1 -f "$OUT/logs/master.log" --pid "$master_pid" | grep --line-buffered -E "round|stop|error|warn" || true
wait "$master_pid" || true
