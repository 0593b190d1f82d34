#!/usr/bin/env bash
# Installs what is missing, configures, builds and runs the test suite; prints ctest's summary.
#   scripts/test.sh            the default suite (well under 20 minutes on 2 cores)
#   scripts/test.sh --long     also the suites tagged [long]
#   BUILD_DIR=... JOBS=...     where to build (default build/) and how many compile jobs
set -euo pipefail
cd "$(dirname "$0")/.."

long=OFF
for arg in "$@"; do
  case "$arg" in
    --long) long=ON ;;
    -h|--help) sed -n '2,5p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown option '$arg' (see --help)" >&2; exit 2 ;;
  esac
done

scripts/setup/setup-deps.sh
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGS_BUILD_TESTS=ON -DGS_LONG_TESTS="$long" >/dev/null
cmake --build "$build" -j "$jobs"
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 900
