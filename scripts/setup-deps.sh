#!/usr/bin/env bash
# Installs the Debian packages gaitswarm builds and runs with. Idempotent: quiet when all is there.
#   scripts/setup-deps.sh          build, test and plot dependencies
#   scripts/setup-deps.sh --fuzz   also clang's libFuzzer runtime (for scripts/fuzz.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libode-dev libeigen3-dev libboost-dev libboost-program-options-dev
  nlohmann-json3-dev libspdlog-dev catch2
  python3 python3-matplotlib
  libjs-three chromium
)
if [[ "${1:-}" == "--fuzz" ]]; then
  packages+=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "setup-deps: installing ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  sudo=sudo
else
  sudo=
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup-deps: done"
