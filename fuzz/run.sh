#!/usr/bin/env bash
# Builds the fuzz targets (fuzz/CMakeLists.txt) with clang and runs each for a
# bounded time on its seed corpus; a finding (crash, sanitizer report, leak,
# timeout) fails the script, and libFuzzer writes the input that found it
# (crash-*, timeout-*) into the build directory.
#   bash fuzz/run.sh [BUILD_DIR] [SECONDS_PER_TARGET]
# Without clang and its libFuzzer runtime (Debian: clang, libclang-rt-14-dev)
# it says so and exits 0.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../build-fuzz}"
seconds="${2:-30}"

if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzzing skipped: clang++ is not installed"
  exit 0
fi
probe="$(mktemp -d)"
trap 'rm -rf "$probe"' EXIT
echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' \
  >"$probe/probe.cpp"
if ! clang++ -fsanitize=fuzzer,address,undefined "$probe/probe.cpp" -o "$probe/probe" \
     >/dev/null 2>&1; then
  echo "fuzzing skipped: clang++ cannot link libFuzzer with ASan and UBSan (libclang-rt-dev)"
  exit 0
fi

start=$(date +%s)
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# No build type: the flags are the targets' own (-O1 -g, assertions on).
cmake -S "$here" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE= "${launcher[@]}" \
  >/dev/null
cmake --build "$build" -j"$(nproc)"
built=$(date +%s)
echo "fuzz targets built in $((built - start)) s"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS=detect_leaks=1
for target in model_file aircraft_file expression saved_run; do
  corpus="$probe/$target"
  mkdir -p "$corpus"
  seeds=("$here/seeds/$target")
  dict="$here/toml.dict"
  case "$target" in
    model_file) seeds+=("$here/../models") ;;
    aircraft_file) dict="$here/aircraft.dict" ;;
    expression) dict="$here/expression.dict" ;;
    saved_run) dict="$here/json.dict" ;;
  esac
  echo "== $target: $seconds s"
  log="$probe/$target.log"
  status=0
  "$build/${target}_fuzzer" -seed=1 -max_total_time="$seconds" -timeout=10 -max_len=8192 \
    -artifact_prefix="$build/" -dict="$dict" -print_final_stats=1 "$corpus" "${seeds[@]}" \
    >"$log" 2>&1 || status=$?
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)|ERROR|SUMMARY|Test unit written" \
    "$log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log"
    echo "fuzzing found a problem in $target (exit $status)"
    exit 1
  fi
done
echo "fuzzing done in $(($(date +%s) - start)) s"
