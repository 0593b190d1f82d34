#!/usr/bin/env bash
# Installs the Debian packages gaitswarm builds and runs with. Idempotent: quiet when all is there;
# otherwise apt's own progress shows while it works.
#   scripts/setup/setup-deps.sh          build, test and plot dependencies
#   scripts/setup/setup-deps.sh --fuzz   also clang's libFuzzer runtime (for scripts/bench/fuzz.sh)
#   scripts/setup/setup-deps.sh --help   this text
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libode-dev libeigen3-dev libboost-dev libboost-program-options-dev
  nlohmann-json3-dev libspdlog-dev catch2 libpagmo-dev
  python3 python3-matplotlib
  libjs-three chromium
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) packages+=(clang libclang-rt-14-dev) ;;
    -h|--help) sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup-deps.sh: unknown option '$arg' (see --help)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ $(id -u) -ne 0 ]]; then
  sudo=sudo
else
  sudo=
fi
export DEBIAN_FRONTEND=noninteractive
# apt's own progress: its Get/Unpacking/Setting up lines, and dpkg's percentage bar on a terminal
progress=(-q)
[[ -t 1 ]] && progress=(-o Dpkg::Progress-Fancy=1)
echo "setup-deps: ${#missing[@]} packages missing (${missing[*]})"
echo "setup-deps: apt-get update, then apt-get install (on a fresh machine about 5 minutes; apt's output follows)"
$sudo apt-get update "${progress[@]}"
$sudo apt-get install -y --no-install-recommends "${progress[@]}" "${missing[@]}"
echo "setup-deps: done"
