#!/usr/bin/env bash
# The main job: a small local PCLPSO search of the fast forward walk (5 minutes by default).
# Installs what is missing, builds, starts one gaitswarm-sim (sync mode, robot collisions off,
# ground truth on), one master, 2 swaps and 2 x 4 particle clients on loopback, shows the master's
# round lines (gBest's F and its speed in m/s), and ends with gBest's figures, where the logs, the
# best gait and the convergence plot are, and the command that shows the gait walking.
#
#   scripts/run.sh [--config FILE] [--minutes M] [--algorithm NAME] [--iterations N] [--out DIR] [--swarms N --particles K] [--view]
#
#   --config FILE     run config (default configs/walk_fast.json, for 5 minutes; configs/command/*.json:
#                     any agent's skill through the command objective, docs/command-objective.md)
#   --minutes M       stop after the first round that ends M minutes after the start (default 5 with
#                     the default config; with --config, the file's stop.wall_seconds if it has one)
#   --algorithm NAME  the config's optimizer instead: clpso, pso, or pagmo2's cmaes, xnes, sade, pso_gen
#                     (CLPSO's keys are dropped for pagmo's; the config used is kept as DIR/input_config.json)
#   --iterations N    override the config's iterations
#   --swarms N        number of swarms (one swap each; default from the config)
#   --particles K     particles (clients) per swarm (default from the config)
#   --out DIR         output folder (default runs/walk-YYYYmmdd-HHMMSS)
#   --view            also start gaitswarm-view and print its address (VIEW_HTTP=HOST:PORT, default 127.0.0.1:8080)
# A config with "refine" (configs/walk_fast.json has one) runs two stages: the search for refine.after
#   of the wall budget (--minutes or stop.wall_seconds), then particles in a box of refine.box of each
#   range around its best for the rest (one starting at that best, refine.keep_best; the others fresh) (DIR/stage-1/, DIR/stage-2/, DIR/stage-2.json; DIR/history.jsonl
#   and DIR/best.json hold both: scripts/lib/refine.py, docs/transfer.md section 6). With refine.starts
#   K > 1 the first stage is K searches of its time / K each, with seeds seed, seed + 100, ...
#   (DIR/stage-1/start-k/), and the refine stage starts from the best of them.
# A config with "validate" (configs/walk_fast.json has one) then walks the run's best few gaits again
#   in many disturbed trials on new seeds, set down as a real server sets a robot down, and keeps the
#   one that walks best there as DIR/validated.json (DIR/validation.jsonl: every candidate's figures;
#   scripts/lib/validate.py, docs/transfer.md section 6): the gait to take to a real server.
#   BUILD_DIR=...     where to build (default build/)
#   SIM_ARGS=...      extra gaitswarm-sim flags (e.g. "--threads 1")
# Ctrl-C stops every process it started. A master that stopped while its swaps and clients still run
#   (they retry for the run's master_s) continues with (README.md, "Runs, logs and outputs"):
#   build/master/gaitswarm-master --listen 127.0.0.1:$(cat DIR/logs/master.port) --resume DIR
#   (a refine run: DIR/stage-1, DIR/stage-1/start-k or DIR/stage-2 for DIR)
set -euo pipefail
cd "$(dirname "$0")/.."

config=configs/walk_fast.json
default_config=1
minutes=""
out=""
overrides=()
swarms="" particles="" algorithm=""
view=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --config) config=$2; default_config=0; shift 2 ;;
    --minutes) minutes=$2; shift 2 ;;
    --algorithm) algorithm=$2; shift 2 ;;
    --iterations) overrides+=(--iterations "$2"); shift 2 ;;
    --swarms) swarms=$2; overrides+=(--swarms "$2"); shift 2 ;;
    --particles) particles=$2; overrides+=(--particles "$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --view) view=1; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -f $config ]] || { echo "run.sh: no config file '$config'" >&2; exit 2; }
if [[ -z $minutes && $default_config -eq 1 ]]; then minutes=5; fi
if [[ -n $minutes ]]; then
  [[ $minutes =~ ^[0-9]+([.][0-9]+)?$ && $minutes != 0 && ! $minutes =~ ^0+([.]0*)?$ ]] ||
    { echo "run.sh: --minutes expects a number of minutes > 0, got '$minutes'" >&2; exit 2; }
  overrides+=(--wall-seconds "$(/usr/bin/python3 -c "import sys; print(float(sys.argv[1]) * 60)" "$minutes")")
fi
read_key() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$config" "$1"; }
# a command objective with a server of its own per client or evaluation needs no shared simulator
own_server=$(/usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1])); \
print(1 if c.get('objective') == 'command' and 'server' in c.get('objective_config', {}) else 0)" "$config")
# UT Austin Villa's agent is not ours: its folder comes from the environment
if grep -q 'UTAV_DIR' "$config"; then
  if [[ -z ${UTAV_DIR:-} ]]; then
    echo "run.sh: $config runs UT Austin Villa's agent: set UTAV_DIR to the folder of their built agentspark" >&2
    echo "  (docs/command-objective.md says how to build it, e.g. ../shared/tools/build-rcssserver3d.sh)" >&2
    exit 2
  fi
  [[ -x $UTAV_DIR/agentspark ]] || { echo "run.sh: UTAV_DIR=$UTAV_DIR holds no executable agentspark" >&2; exit 2; }
fi

# ---- build ---------------------------------------------------------------------------------
scripts/setup/setup-deps.sh
build=${BUILD_DIR:-build}
echo "run.sh: building in $build/ (first time: a few minutes; the whole output goes to $build/run-build.log)"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
# the build's percentage (make's "[ 42%]" or ninja's "[12/80]") per program, one line each time it
# changes (rewritten in place on a terminal); on failure the log's last lines
show_percent() {
  local label=$1 last="" pct line
  while IFS= read -r line; do
    if [[ $line =~ ^\[\ *([0-9]+)%\] ]]; then pct=${BASH_REMATCH[1]}
    elif [[ $line =~ ^\[([0-9]+)/([0-9]+)\] ]]; then pct=$((100 * BASH_REMATCH[1] / BASH_REMATCH[2]))
    else continue; fi
    [[ $pct == "$last" ]] && continue
    last=$pct
    if [[ -t 1 ]]; then printf '\rrun.sh: build %s %3d%%' "$label" "$pct"; else echo "run.sh: build $label $pct%"; fi
  done
  [[ -t 1 && -n $last ]] && echo
  return 0
}
: >"$build/run-build.log"
programs=(gaitswarm-sim gaitswarm-master gaitswarm-swap gaitswarm-agent)
if [[ $view -eq 1 ]]; then programs+=(gaitswarm-view); fi
for ((i = 0; i < ${#programs[@]}; ++i)); do
  if ! cmake --build "$build" -j "$(nproc)" --target "${programs[i]}" 2>&1 | tee -a "$build/run-build.log" |
      show_percent "$((i + 1))/${#programs[@]} ${programs[i]}"; then
    echo "run.sh: the build failed; the end of $build/run-build.log:" >&2
    tail -n 40 "$build/run-build.log" >&2
    exit 1
  fi
done
bin=$build
# the command objective's examples run our own programs from here
GAITSWARM_BIN=$(cd "$build" && pwd)
export GAITSWARM_BIN

swarms=${swarms:-$(read_key swarms)}
particles=${particles:-$(read_key particles)}
out=${out:-runs/walk-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out/logs"
if [[ -n $algorithm ]]; then
  # the config with another optimizer (experiment 1b: CMA-ES on the fast walk, results/README.md)
  /usr/bin/python3 - "$config" "$algorithm" "$out/input_config.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["algorithm"] = sys.argv[2]
if sys.argv[2] not in ("clpso", "pso"):
    for k in ("variant", "c1", "c2", "w0", "w1", "refresh_gap", "vmax_fraction", "adopt_migrant", "boundary"):
        c.pop(k, None)
    if c.pop("refine", None) is not None:
        print(f"run.sh: --algorithm {sys.argv[2]} has no particles to refine: one stage only")
json.dump(c, open(sys.argv[3], "w"), indent=1)
PY
  config=$out/input_config.json
fi
export GAITSWARM_TOKEN=${GAITSWARM_TOKEN:-$(head -c 16 /dev/urandom | od -An -tx1 | tr -d ' \n')}

# ---- processes -----------------------------------------------------------------------------
pids=()
cleanup() {
  trap - INT TERM EXIT
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  pids=()
}
trap 'echo; echo "run.sh: stopping"; cleanup; exit 130' INT TERM
trap cleanup EXIT

# waits for a port file and prints its first number
port_of() {
  for _ in $(seq 100); do
    [[ -s $1 ]] && { cut -d' ' -f1 "$1"; return; }
    sleep 0.1
  done
  echo "run.sh: $2 did not start; the end of ${1%.port}.log:" >&2
  tail -n 5 "${1%.port}.log" >&2 2>/dev/null || true
  exit 1
}

# one search: a simulator, the master, the swaps and the clients, with config $1 into folder $2
# (more master flags after them); sets status to the master's exit status
run_stage() {
  local config=$1 out=$2
  shift 2
  mkdir -p "$out/logs"
  trap 'echo; echo "run.sh: stopping"; cleanup; exit 130' INT TERM
  trap cleanup EXIT
  if [[ $own_server -eq 0 ]]; then
    "$bin/sim_server/gaitswarm-sim" --sync --no-robot-collisions --sense-mypos --agent-port 0 --monitor-port 0 \
      --sync-timeout-ms 10000 --port-file "$out/logs/sim.port" --log-level warn ${SIM_ARGS:-} >"$out/logs/sim.log" 2>&1 &
    pids+=($!)
    sim_port=$(port_of "$out/logs/sim.port" gaitswarm-sim)
    monitor_port=$(cut -d' ' -f2 "$out/logs/sim.port")
  else
    sim_port=3100 monitor_port=3200  # unused: every client starts its own servers
  fi

  if [[ $view -eq 1 ]]; then
    view_http=${VIEW_HTTP:-127.0.0.1:8080}
    "$bin/view/gaitswarm-view" --sim 127.0.0.1:"$monitor_port" --run "$out" --http "$view_http" \
      --port-file "$out/logs/view.port" >"$out/logs/view.log" 2>&1 &
    pids+=($!)
    view_port=$(port_of "$out/logs/view.port" gaitswarm-view)
    echo "run.sh: watch it at http://${view_http%:*}:$view_port/ (until the run ends)"
  fi

  "$bin/master/gaitswarm-master" --listen 127.0.0.1:0 --config "$config" "$@" --out "$out" \
    --port-file "$out/logs/master.port" >"$out/logs/master.log" 2>&1 &
  master_pid=$!
  pids+=($master_pid)
  master_port=$(port_of "$out/logs/master.port" gaitswarm-master)

  for ((s = 0; s < swarms; ++s)); do
    "$bin/swap/gaitswarm-swap" --master 127.0.0.1:"$master_port" --listen 127.0.0.1:0 --swarm "$s" \
      --port-file "$out/logs/swap$s.port" >"$out/logs/swap$s.log" 2>&1 &
    pids+=($!)
  done
  for ((s = 0; s < swarms; ++s)); do
    swap_port=$(port_of "$out/logs/swap$s.port" "gaitswarm-swap $s")
    for ((c = 0; c < particles; ++c)); do
      "$bin/agent/gaitswarm-agent" client --swap 127.0.0.1:"$swap_port" --client "$c" \
        --sim 127.0.0.1:"$sim_port" --monitor-port "$monitor_port" >"$out/logs/client-$s-$c.log" 2>&1 &
      pids+=($!)
    done
  done
  if [[ $own_server -eq 0 ]]; then
    echo "run.sh: $swarms swarms x $particles particles on one gaitswarm-sim (127.0.0.1:$sim_port); output in $out"
  else
    echo "run.sh: $swarms swarms x $particles particles, each evaluation with a server of its own; output in $out"
  fi

  # progress: the master's round lines, until it stops
  tail -n +1 -f "$out/logs/master.log" --pid "$master_pid" | grep --line-buffered -E "round|stop|error|warn" || true
  wait "$master_pid" && status=0 || status=$?
  cleanup
}

# the refine stage (the config's "refine", scripts/lib/refine.py): a first search for its share of
# the wall time, then a second in a smaller box around the first's best (one particle there, the rest fresh)
refine=0
/usr/bin/python3 scripts/lib/refine.py check "$config" && refine=1 || { rc=$?; [[ $rc -eq 1 ]] || exit 2; }
if [[ $refine -eq 0 ]]; then
  run_stage "$config" "$out" "${overrides[@]}"
else
  # the flags of array $2 without flag $1 and its value, into array $3
  without_flag() {
    local -n from=$2 into=$3
    local k
    into=()
    for ((k = 0; k < ${#from[@]}; ++k)); do
      if [[ ${from[k]} == "$1" ]]; then ((++k)); continue; fi
      into+=("${from[k]}")
    done
  }
  # the wall budget (--minutes, else the config's stop.wall_seconds; 0: none, each stage its
  # iterations) and the first stage's share of it, s
  read -r budget first starts < <(/usr/bin/python3 scripts/lib/refine.py budget "$config" "$minutes")
  without_flag --wall-seconds overrides stage_flags
  t_start=$(date +%s.%N)
  firsts=()
  if [[ $starts -eq 1 ]]; then
    first_flags=()
    [[ $budget != 0 ]] && first_flags=(--wall-seconds "$first")
    echo "run.sh: stage 1 of 2: the search (${first%.*} s of ${budget%.*}), then the refine stage around its best"
    run_stage "$config" "$out/stage-1" "${stage_flags[@]}" "${first_flags[@]}"
    firsts=("$out/stage-1")
    best1=$out/stage-1
  else
    # several short searches, each with its own seed, one after another; the refine stage starts
    # from the best of them
    share=$(/usr/bin/python3 -c "import sys; print(float(sys.argv[1]) / int(sys.argv[2]))" "$first" "$starts")
    first_flags=()
    [[ $budget != 0 ]] && first_flags=(--wall-seconds "$share")
    mkdir -p "$out/stage-1"
    for ((k = 1; k <= starts; ++k)); do
      /usr/bin/python3 scripts/lib/refine.py start "$config" "$k" "$out/stage-1/start-$k.json"
      echo "run.sh: stage 1 of 2, start $k of $starts: the search (${share%.*} s of ${budget%.*}; config $out/stage-1/start-$k.json)"
      run_stage "$out/stage-1/start-$k.json" "$out/stage-1/start-$k" "${stage_flags[@]}" "${first_flags[@]}"
      [[ $status -eq 0 && -f $out/stage-1/start-$k/best.json ]] || break
      firsts+=("$out/stage-1/start-$k")
    done
    best1=$( ((${#firsts[@]})) && /usr/bin/python3 scripts/lib/refine.py best "${firsts[@]}" || echo "$out/stage-1/none")
    [[ -f $best1/best.json ]] && echo "run.sh: the best start is ${best1##*/} ($(/usr/bin/python3 -c \
      "import json,sys; print('F %.4g' % json.load(open(sys.argv[1]))['fitness'])" "$best1/best.json"))"
  fi
  if [[ $status -eq 0 && -f $best1/best.json ]]; then
    left=$(/usr/bin/python3 -c "import sys,time; b=float(sys.argv[1]); print(max(60.0, b - (time.time() - float(sys.argv[2]))) if b else 0)" \
      "$budget" "$t_start")
    /usr/bin/python3 scripts/lib/refine.py stage2 "$config" "$best1" "$out/stage-2.json" "$left"
    echo "run.sh: stage 2 of 2: the refine stage (${left%.*} s), config $out/stage-2.json"
    # the swarms' shape stays the first stage's (--swarms, --particles); the iterations are the stage's
    without_flag --iterations stage_flags stage2_flags
    run_stage "$out/stage-2.json" "$out/stage-2" "${stage2_flags[@]}"
  fi
  if [[ -f $best1/best.json ]]; then
    /usr/bin/python3 scripts/lib/refine.py merge "$out" "${firsts[@]}" "$out/stage-2"
    mkdir -p "$out/logs"
    for f in "${firsts[@]}"; do
      tag=${f#"$out"/}
      cp "$f/logs/master.log" "$out/logs/master-${tag//\//-}.log" 2>/dev/null || true
    done
    cp "$out/stage-2/logs/master.log" "$out/logs/master-stage-2.log" 2>/dev/null || true
  fi
fi

# ---- what came out --------------------------------------------------------------------------
echo
if [[ $status -ne 0 || ! -f $out/best.json ]]; then
  echo "run.sh: the master ended with status $status; see $out/logs/master.log (a refine run: $out/stage-*/logs/)" >&2
  exit 1
fi
# the validation stage (the config's "validate", scripts/lib/validate.py)
validated=0
if /usr/bin/python3 scripts/lib/validate.py check "$config"; then
  echo "run.sh: validation: the run's best gaits again, on seeds the search did not see"
  /usr/bin/python3 scripts/lib/validate.py run "$config" "$out" "$bin" && validated=1 \
    || echo "run.sh: the validation failed; $out/best.json is the search's best" >&2
else
  rc=$?; [[ $rc -eq 1 ]] || exit 2
fi
/usr/bin/python3 scripts/analysis/plot-run.py "$out" >/dev/null 2>&1 || echo "run.sh: the plot failed (python3-matplotlib?)"
echo "run.sh: done."
# gBest's figures, from best.json (the master's last round line says the same)
/usr/bin/python3 - "$out/best.json" <<'PY' || true
import json, sys
b = json.load(open(sys.argv[1]))
q = b.get("quantity", "F")
speed = b.get("speed")
line = f"  gBest:       {q} {b['fitness']:.4g}"
if isinstance(speed, (int, float)):
    line += f", {speed:.3f} m/s in its trials"
line += f" (round {b.get('round')}, {b.get('evaluations')} evaluations)"
print(line)
PY
if [[ $refine -eq 1 ]]; then
  if [[ $starts -eq 1 ]]; then
    echo "  logs:        $out/stage-1/logs/, $out/stage-2/logs/ (master.log, swap*.log, client-*.log, sim.log)"
    echo "  stages:      $out/stage-1/ (the search), $out/stage-2/ (the refine stage; its config: $out/stage-2.json)"
  else
    echo "  logs:        $out/stage-1/start-*/logs/, $out/stage-2/logs/ (master.log, swap*.log, client-*.log, sim.log)"
    echo "  stages:      $out/stage-1/start-1..$starts/ (the searches), $out/stage-2/ (the refine stage around ${best1#"$out"/}'s best; its config: $out/stage-2.json)"
  fi
else
  echo "  logs:        $out/logs/ (master.log, swap*.log, client-*.log, sim.log)"
fi
echo "  history:     $out/history.jsonl"
echo "  best gait:   $out/best.json"
if [[ $validated -eq 1 ]]; then
  /usr/bin/python3 - "$out/validated.json" <<'PY' || true
import json, sys
v = json.load(open(sys.argv[1]))["validation"]
print(f"  validated:   {sys.argv[1]} (candidate {v['candidate']} of {v['of']}: F {v['F']:.4g}, {v['speed']:.3f} m/s, "
      f"falls {v['falls']}/{v['trials']} on new seeds; take this one to a real server)")
PY
fi
[[ -f $out/convergence.png ]] && echo "  plot:        $out/convergence.png"
[[ -f $out/validation.png ]] && echo "  validation:  $out/validation.png (each candidate on new seeds against the search)"
# the gait to walk: the validated one when the run has it
gait=$out/best.json
[[ $validated -eq 1 ]] && gait=$out/validated.json
if grep -q '"objective": "command"' "$out/best.json"; then
  echo "  score it again: $bin/agent/gaitswarm-agent evaluate --config $config --position $out/best.json --repeats 3"
  echo "                  (a real rcssserver3d instead: its --help)"
else
  echo "  replay it:   $bin/agent/gaitswarm-agent trial --gait $gait   (against a running gaitswarm-sim --sync --sense-mypos; --move-start: as a real server starts it)"
fi
if grep -q '"gait"' "$out/best.json"; then
  echo "  watch it walk (a simulator and an agent of its own, in a loop; open the address it prints in a browser):"
  echo "    $bin/view/gaitswarm-view --gait $gait"
fi
