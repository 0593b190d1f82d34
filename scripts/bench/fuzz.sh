#!/usr/bin/env bash
# Builds the proto fuzz targets with clang, libFuzzer, ASan and UBSan in build-fuzz/ and runs them.
#   scripts/bench/fuzz.sh SECONDS     total fuzzing time, split evenly between the two targets
#                               (gs-sexp_fuzz: every proto parser; gs-frame_fuzz: the frame decoder)
#   FUZZ_RUNS=N scripts/bench/fuzz.sh SECONDS
#                               also stop each target after N executions (libFuzzer's -runs),
#                               whichever of the two limits comes first
# The corpora start from the recorded messages in tests/data/ and live in build-fuzz/corpus/.
# Prints each target's executions and result; exits non-zero when a target finds a crash
# (the input is left in build-fuzz/artifacts/).
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds=${1:-}
if [[ -z "$seconds" || ! "$seconds" =~ ^[0-9]+$ || "$seconds" -lt 2 ]]; then
  echo "usage: scripts/bench/fuzz.sh SECONDS   (total, at least 2; split between the two targets)" >&2
  exit 2
fi
per_target=$((seconds / 2))
runs_limit=${FUZZ_RUNS:-}
if [[ -n "$runs_limit" && ! "$runs_limit" =~ ^[0-9]+$ ]]; then
  echo "FUZZ_RUNS must be a number of executions, got '$runs_limit'" >&2
  exit 2
fi

scripts/setup/setup-deps.sh --fuzz
build=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGS_FOLDERS="common;proto" \
  -DGS_BUILD_TESTS=OFF -DGS_FUZZ=ON >/dev/null
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target gs-sexp_fuzz gs-frame_fuzz >/dev/null

# seed corpora: every recorded message, and for the decoder the same messages framed
corpus=$build/corpus
mkdir -p "$corpus/sexp" "$corpus/frame" "$build/artifacts"
if [[ -z "$(ls -A "$corpus/sexp")" ]]; then
  for f in tests/data/agent_nao.txt tests/data/agent_nao_hetero4.txt tests/data/agent_nao_stock_realtime.txt \
           tests/data/monitor.txt; do
    awk -F'\t' -v out="$corpus/sexp/$(basename "$f" .txt)" '!/^#/ && NF >= 4 {
      printf "%s", $4 > (out "_" NR); close(out "_" NR) }' "$f"
  done
  grep -o 'sending on monitor port: .*' tests/data/trainer_commands.txt | sed 's/^sending on monitor port: //' |
    awk -v out="$corpus/sexp/trainer" '{ printf "%s", $0 > (out "_" NR); close(out "_" NR) }'
  printf '%s' '{"type":"pbest","version":2,"token":"t","client":4,"iteration":12,"position":[0.1,0.2],"fitness":-3.5}' \
    >"$corpus/sexp/json_pbest"
  printf '%s' '{"type":"hello","version":2,"token":"t","role":"client","swarm":1,"client":2}' >"$corpus/sexp/json_hello"
fi
if [[ -z "$(ls -A "$corpus/frame")" ]]; then
  # two header bytes (cap, chunking), then frames of recorded messages
  i=0
  for f in "$corpus"/sexp/agent_nao_1[0-9] "$corpus"/sexp/monitor_[2-6] "$corpus"/sexp/trainer_*; do
    [[ -f "$f" ]] || continue
    i=$((i + 1))
    python3 - "$f" "$corpus/frame/seed_$i" "$i" <<'PY'
import struct, sys
payload = open(sys.argv[1], 'rb').read()
n = int(sys.argv[3])
with open(sys.argv[2], 'wb') as out:
    out.write(bytes([200 if n % 2 else 100, n % 97]))
    out.write(struct.pack('>I', len(payload)) + payload + struct.pack('>I', 5) + b'(syn)')
PY
  done
fi

status=0
run() {
  local target=$1 dir=$2
  shift 2
  local log=$build/$target.log
  echo "== $target: ${per_target}s${runs_limit:+ or $runs_limit executions}"
  set +e
  "$build/proto/fuzz/$target" "$dir" -max_total_time="$per_target" ${runs_limit:+-runs="$runs_limit"} -max_len=16384 \
    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/artifacts/$target-" "$@" >"$log" 2>&1
  local rc=$?
  set -e
  local runs
  runs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 || true)
  echo "   ${runs:-no 'Done' line (see $log)}"
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" | sed 's/^/   /' || true
  grep -E 'cov: [0-9]+' "$log" | tail -1 | sed 's/^/   last: /' || true
  if [[ $rc -eq 0 ]]; then
    echo "   result: PASS (no crash, leak, timeout or sanitizer report)"
  else
    echo "   result: FAIL (exit $rc); see $log and $build/artifacts/"
    grep -E 'ERROR|SUMMARY|runtime error' "$log" | head -5 | sed 's/^/   /' || true
    status=1
  fi
}
run gs-sexp_fuzz "$corpus/sexp" -dict=proto/fuzz/sexp.dict
run gs-frame_fuzz "$corpus/frame"
exit $status
