#!/usr/bin/env bash
# One-step set-up on a fresh Debian 12 machine (as root, or with sudo):
#   bash scripts/bootstrap.sh main   install, build, run the HP115 main job
#   bash scripts/bootstrap.sh test   install, build, run the whole test suite
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-main}"
packages=(g++ make cmake pkg-config libeigen3-dev libtomlplusplus-dev libcli11-dev
          nlohmann-json3-dev libfmt-dev libgtest-dev libbenchmark-dev libboost1.81-dev)

sudo_if_needed() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo_if_needed apt-get update -qq
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

build_dir="${BIFCTL_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j"$(nproc)"

case "$mode" in
  main)
    "$build_dir/bifctl" hopf hp115 --param alpha --from 0.05 --to 0.6
    ;;
  test)
    # Optional: AUTO-07p (and gfortran, which it compiles models with) for the
    # cross-check in tests/auto07p_test.cpp, which is skipped without it.
    aux_missing=()
    for p in auto-07p gfortran; do
      dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || aux_missing+=("$p")
    done
    if [ "${#aux_missing[@]}" -gt 0 ]; then
      echo "installing (optional): ${aux_missing[*]}"
      aux_install() {
        sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${aux_missing[@]}" >/dev/null
      }
      aux_install || { sudo_if_needed apt-get update -qq && aux_install; } ||
        echo "auto-07p unavailable: the AUTO cross-check will be skipped"
    fi
    cd "$build_dir"
    ctest --output-on-failure -j"$(nproc)"
    ;;
  *)
    echo "usage: bash scripts/bootstrap.sh [main|test]" >&2
    exit 2
    ;;
esac
