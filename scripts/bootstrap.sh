#!/usr/bin/env bash
# One-step set-up on a fresh Debian 12 machine (as root, or with sudo):
#   bash scripts/bootstrap.sh main   install, build, run the HP115 main job
#   bash scripts/bootstrap.sh test   install, build, run the whole test suite
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-main}"
packages=(g++ make cmake pkg-config lld libeigen3-dev libtomlplusplus-dev libcli11-dev
          nlohmann-json3-dev libfmt-dev libgtest-dev libbenchmark-dev libboost1.81-dev time)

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

# The charting library of the HTML reports (and, for the tests, the browser
# driver) from the npm registry into web/node_modules; CMake embeds the
# library into the binary. Debian's npm when there is none on PATH.
if ! command -v npm >/dev/null 2>&1; then
  echo "installing: npm"
  sudo_if_needed apt-get update -qq
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq npm >/dev/null
fi
if [ ! -f web/node_modules/plotly.js-cartesian-dist-min/plotly-cartesian.min.js ] ||
   [ ! -d web/node_modules/playwright-core ] ||
   [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  (cd web && npm ci --no-audit --no-fund --loglevel=error)
fi

build_dir="${BIFCTL_BUILD_DIR:-build}"
# BIFCTL_UNITY_BUILD: the library compiled in batches of sources, a third
# less compile time for a full build (CMakeLists.txt).
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DBIFCTL_UNITY_BUILD=ON >/dev/null
case "$mode" in
  main) cmake --build "$build_dir" -j"$(nproc)" --target bifctl ;;  # only what the main job runs
  *) cmake --build "$build_dir" -j"$(nproc)" ;;
esac

case "$mode" in
  main)
    "$build_dir/bifctl" hopf hp115 --param alpha --from 0.05 --to 0.6
    # The HTML report: open loop, the cubic law of docs/design.md (beta2 four
    # times as negative) as closed loop, a basin map; prints where it is.
    echo
    "$build_dir/bifctl" report hp115 --param alpha --from 0.05 --to 0.6 \
      --input dCn --measure beta --terms cubic --target-beta2 -10.22 \
      --basin phi=-1:1:31 --basin p=-2:2:31 --out "$build_dir/hp115-report.html"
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
    # Optional: Debian's chromium for the browser test of the HTML report
    # (tests/report_browser_test.cpp), which is skipped without it.
    if ! command -v chromium >/dev/null 2>&1; then
      echo "installing (optional): chromium"
      sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null ||
        { sudo_if_needed apt-get update -qq &&
          sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; } ||
        echo "chromium unavailable: the browser test of the HTML report will be skipped"
    fi
    # Optional: clang and its libFuzzer runtime for the fuzz targets
    # (fuzz/run.sh, docs/fuzzing.md), which are skipped without them.
    fuzz_missing=()
    for p in clang libclang-rt-dev; do
      dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || fuzz_missing+=("$p")
    done
    if [ "${#fuzz_missing[@]}" -gt 0 ]; then
      echo "installing (optional): ${fuzz_missing[*]}"
      fuzz_install() {
        sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${fuzz_missing[@]}" >/dev/null
      }
      fuzz_install || { sudo_if_needed apt-get update -qq && fuzz_install; } ||
        echo "clang/libFuzzer unavailable: the fuzz targets will be skipped"
    fi
    (cd "$build_dir" && ctest --output-on-failure -j"$(nproc)")
    # The suite again under AddressSanitizer and UndefinedBehaviorSanitizer
    # (CMake option BIFCTL_SANITIZE), in a build of its own without the
    # benchmarks: any finding fails its test. Leaks are findings too.
    sanitize_dir="${build_dir}-sanitize"
    cmake -S . -B "$sanitize_dir" -DCMAKE_BUILD_TYPE=Release -DBIFCTL_SANITIZE=ON \
      -DBIFCTL_BUILD_BENCHMARKS=OFF -DBIFCTL_UNITY_BUILD=ON >/dev/null
    cmake --build "$sanitize_dir" -j"$(nproc)"
    (cd "$sanitize_dir" &&
      ASAN_OPTIONS=detect_leaks=1 \
      UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --output-on-failure -j"$(nproc)")
    # The four fuzz targets, 10 s each on their seed corpora (with their
    # build about 4 minutes on 2 cores; longer runs: docs/fuzzing.md).
    bash fuzz/run.sh "$build_dir/fuzz" 10
    ;;
  *)
    echo "usage: bash scripts/bootstrap.sh [main|test]" >&2
    exit 2
    ;;
esac
