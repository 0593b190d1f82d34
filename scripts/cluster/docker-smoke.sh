#!/usr/bin/env bash
# The containers end to end (not in the default test suite: it builds the image and runs a walk
# optimisation, several minutes). Steps, each checked, each printed:
#   1. the base image (scripts/cluster/docker-base.sh) and the image, built through the compose file;
#   2. a short walk run of docker/compose.yaml (1 simulator, the master, 2 swaps, 4 clients per
#      swarm; a report round every iteration), with the token given as a secret file;
#   3. history.jsonl grows and best.json appears in the master's volume;
#   4. the master's process is killed (SIGKILL from outside, as a crash); Docker's restart policy
#      starts it again and it resumes from its checkpoint;
#   5. the run ends: every report round is in history.jsonl exactly once, gBest never got worse,
#      best.json holds the final gBest;
#   6. everything is torn down (containers, the network, the volume) and checked gone.
#
#   scripts/cluster/docker-smoke.sh [--compose "docker compose"|docker-compose] [--iterations N] [--keep]
#
#   --compose CMD    the compose command (default: `docker compose` when it answers, else docker-compose)
#   --iterations N   the walk run's iterations (default 10: report rounds 1..N+1)
#   --keep           leave the stack up at the end (no teardown check)
#   --no-build       use the gaitswarm:latest image there is
# Needs a running Docker engine (dockerd) and root for scripts/cluster/docker-base.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."

compose_cmd="" iterations=10 keep=0 build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --compose) compose_cmd=$2; shift 2 ;;
    --iterations) iterations=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "docker-smoke.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [[ -z $compose_cmd ]]; then
  if docker compose version >/dev/null 2>&1; then compose_cmd="docker compose"; else compose_cmd=docker-compose; fi
fi
say() { echo "docker-smoke.sh: $*"; }
fail() { say "FAIL: $*"; exit 1; }
start_s=$SECONDS
elapsed() { echo "$((SECONDS - start_s)) s"; }

project=gssmoke$$
run_dir=/runs/walk_forward
secret_dir=$(mktemp -d /tmp/gs-smoke.XXXXXX)
# under compose the secret is bind-mounted: it must be readable by the image's user (uid 10001)
head -c 16 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$secret_dir/token"
chmod 0755 "$secret_dir"
chmod 0644 "$secret_dir/token"
export GAITSWARM_TOKEN="" GAITSWARM_TOKEN_SECRET=$secret_dir/token
export GS_MASTER_FLAGS="--iterations $iterations --migration-period 1"
compose() { $compose_cmd -f docker/compose.yaml -p "$project" "$@"; }
# the container of a service (running or not), by the labels both compose versions set
cid() { docker ps -aq --filter "label=com.docker.compose.project=$project" --filter "label=com.docker.compose.service=$1" | head -n1; }
teardown() {
  local rc=$?
  trap - EXIT INT TERM
  if [[ $keep -eq 0 ]]; then compose down -v --remove-orphans >/dev/null 2>&1 || true; fi
  rm -rf "$secret_dir"
  exit "$rc"
}
trap teardown EXIT
trap 'say interrupted; exit 130' INT TERM

# ---- 1. images -------------------------------------------------------------------------------------
docker info >/dev/null 2>&1 || fail "no Docker engine answers (start dockerd first)"
say "compose command: $compose_cmd ($($compose_cmd version 2>/dev/null | head -n1))"
if [[ $build -eq 1 ]]; then
  scripts/cluster/docker-base.sh
  say "building gaitswarm:latest through the compose file"
  compose build >"$secret_dir/build.log" 2>&1 || { tail -n 30 "$secret_dir/build.log"; fail "the build failed"; }
fi
say "image gaitswarm:latest: $(docker image inspect -f '{{.Size}}' gaitswarm:latest | awk '{printf "%.1f MB", $1/1e6}')" \
    "(user $(docker image inspect -f '{{.Config.User}}' gaitswarm:latest)," \
    "health check: $(docker image inspect -f '{{join .Config.Healthcheck.Test " "}}' gaitswarm:latest))"

# ---- 2. the run --------------------------------------------------------------------------------------
compose up -d >"$secret_dir/up.log" 2>&1 || { cat "$secret_dir/up.log"; fail "compose up failed"; }
say "up: $(docker ps -q --filter "label=com.docker.compose.project=$project" | wc -l) containers ($(compose ps --services | sort | tr '\n' ' '))"
master=$(cid master)
volume=$(docker inspect -f '{{range .Mounts}}{{if eq .Destination "/runs"}}{{.Name}}{{end}}{{end}}' "$master")
data=$(docker volume inspect -f "{{.Mountpoint}}" "$volume")${run_dir#/runs}
say "the master's run folder: volume $volume ($data on this engine)"
lines() { [[ -f $data/history.jsonl ]] && wc -l <"$data/history.jsonl" || echo 0; }
wait_until() {  # wait_until SECONDS WHAT COMMAND...
  local end=$((SECONDS + $1)) what=$2
  shift 2
  until "$@"; do
    ((SECONDS < end)) || { compose logs --tail 20 master >&2 || true; fail "$what within $1 s"; }
    sleep 1
  done
}
at_least() { (($(lines) >= $1)); }

# ---- 3. history grows, best.json appears ----------------------------------------------------------
wait_until 600 "the first report round" at_least 1
first=$(lines)
wait_until 600 "history.jsonl growing past $first lines" at_least $((first + 1))
[[ -f $data/best.json ]] || fail "no best.json after $(lines) rounds"
say "history.jsonl grows: $first -> $(lines) rounds; best.json: F = $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["fitness"])' "$data/best.json") ($(elapsed))"
health=$(docker inspect -f '{{if .State.Health}}{{.State.Health.Status}}{{end}}' "$master")
say "health: master $health, sim $(docker inspect -f '{{.State.Health.Status}}' "$(cid sim)"), swap0 $(docker inspect -f '{{.State.Health.Status}}' "$(cid swap0)")"

# ---- 4. kill the master mid-run ---------------------------------------------------------------------
restarts=$(docker inspect -f '{{.RestartCount}}' "$master")
kill -KILL "$(docker inspect -f '{{.State.Pid}}' "$master")"
sleep 0.5
# the last round the dead master closed: its checkpoint's (history.jsonl may hold it or not)
killed_after=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["round"])' "$data/checkpoint.json")
say "killed the master's process (SIGKILL) after round $killed_after (history.jsonl: $(lines) lines)"
restarted() { (($(docker inspect -f '{{.RestartCount}}' "$master") > restarts)) && [[ $(docker inspect -f '{{.State.Running}}' "$master") == true ]]; }
wait_until 60 "Docker restarting the master" restarted
resumed() { docker logs "$master" 2>&1 | grep -q "\[master\] resuming"; }
wait_until 60 "the restarted master resuming" resumed
say "restarted by Docker (restart count $(docker inspect -f '{{.RestartCount}}' "$master")): $(docker logs "$master" 2>&1 | grep -m1 -o '\[master\] resuming.*')"

# ---- 5. the end of the run ----------------------------------------------------------------------------
finished() { [[ $(docker inspect -f '{{.State.Status}}' "$master") == exited ]]; }
wait_until 1200 "the run finishing" finished
code=$(docker inspect -f '{{.State.ExitCode}}' "$master")
[[ $code -eq 0 ]] || fail "the master exited with $code"
python3 - "$data" "$iterations" "$killed_after" <<'EOF' || fail "the history does not hold up"
import json, sys
data, iterations, killed_after = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = [json.loads(l) for l in open(data + "/history.jsonl") if l.strip()]
best = json.load(open(data + "/best.json"))
rounds = [r["round"] for r in rows]
expected = list(range(1, iterations + 2))  # migration period 1: a report round per iteration 0..N
g = [r["gbest_F"] for r in rows]  # the walk fitness F, maximised (in old and new history lines)
worse = [rows[i]["round"] for i in range(1, len(g)) if g[i] < g[i - 1]]
problems = []
if rounds != expected: problems.append(f"rounds {rounds}, expected {expected}")
if worse: problems.append(f"gBest got worse at rounds {worse}")
if best["fitness"] != g[-1]: problems.append(f"best.json F {best['fitness']} is not the last gBest F {g[-1]}")
if rows[-1]["stop"] is None: problems.append("the last round has no stop reason")
print(f"docker-smoke.sh: {len(rows)} report rounds {rounds[0]}..{rounds[-1]} (expected {len(expected)}, killed after {killed_after}), "
      f"none twice or missing: {rounds == expected}; gBest F by round: {' '.join(f'{x:.4g}' for x in g)}; monotone: {not worse}; "
      f"stop: {rows[-1]['stop']}; best.json F {best['fitness']:.6g} (round {best['round']})")
for p in problems: print("docker-smoke.sh: FAIL:", p)
sys.exit(1 if problems else 0)
EOF
say "the run finished, master exit code 0 ($(elapsed))"
swaps_ok=$(for s in swap0 swap1; do docker inspect -f '{{.State.ExitCode}}' "$(cid $s)"; done | tr '\n' ' ')
say "swap exit codes: $swaps_ok; what the swaps saw of the master's death:" \
    "$(for s in swap0 swap1; do docker logs "$(cid $s)" 2>&1 | grep -cE 'master link lost|answered again|reconnect'; done | paste -sd' ') lines" \
    "(swap0 swap1); the master's: $(docker logs "$master" 2>&1 | grep -cE 'answered again') lBests of a closed round answered again"

# ---- 6. teardown ----------------------------------------------------------------------------------------
if [[ $keep -eq 1 ]]; then say "--keep: the stack $project stays up"; exit 0; fi
network=$(docker inspect -f '{{range $k, $v := .NetworkSettings.Networks}}{{$k}}{{end}}' "$master")
compose down -v --remove-orphans >/dev/null 2>&1
left_c=$(docker ps -aq --filter "label=com.docker.compose.project=$project" | wc -l)
left_n=$(docker network ls -q --filter "name=$network" | wc -l)
left_v=$(docker volume ls -q --filter "name=$volume" | wc -l)
say "torn down: containers left $left_c, network $network left $left_n, volume $volume left $left_v"
((left_c + left_n + left_v == 0)) || fail "something was left behind"
say "PASS ($(elapsed))"
