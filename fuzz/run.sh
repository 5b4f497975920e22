#!/usr/bin/env bash
# Builds the libFuzzer harnesses in fuzz/ with clang and runs each for a while, two at a time.
#   bash fuzz/run.sh [SECONDS_PER_HARNESS] [WORK_DIR] [HARNESS...]
# Defaults: 60 s, build-fuzz, every harness (obj off ply run_directory motion body). The corpus grows in
# WORK_DIR/corpus/<harness> (fuzz/seeds/<harness> is read as well); a finding is written to
# WORK_DIR/artifacts/<harness>-crash-... (or -leak-, -timeout-, -oom-) and makes the script exit 1.
# Needs clang++ (14 or later) and its runtime libraries: Debian's clang-14 and libclang-rt-14-dev.
# CXX_FUZZ overrides the compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
work=${2:-build-fuzz}
shift $(($# < 2 ? $# : 2))
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(obj off ply run_directory motion body)
cxx=${CXX_FUZZ:-$(command -v clang++ || command -v clang++-14)}

mesh_sources=(src/io/mesh_reader.cpp src/io/ply_reader.cpp src/core/error.cpp)
run_directory_sources=(src/io/run_directory.cpp src/io/csv_table.cpp src/io/npy.cpp src/io/atomic_file.cpp
  src/core/axis.cpp src/core/error.cpp)
motion_sources=(src/sequences/motion_file.cpp src/sequences/definition_lines.cpp src/sequences/expression.cpp
  src/core/error.cpp)
body_sources=(src/sequences/body_file.cpp src/sequences/definition_lines.cpp src/sequences/expression.cpp
  src/core/error.cpp)

build() {
  local harness=$1 sources
  case $harness in
    obj | off | ply) sources=("${mesh_sources[@]}") ;;
    run_directory) sources=("${run_directory_sources[@]}") ;;
    motion) sources=("${motion_sources[@]}") ;;
    body) sources=("${body_sources[@]}") ;;
    *) echo "fuzz/run.sh: unknown harness '$harness'" >&2; return 2 ;;
  esac
  "$cxx" -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -Iinclude -Isrc -I/usr/include/eigen3 "fuzz/fuzz_$harness.cpp" "${sources[@]}" -o "$work/fuzz_$harness"
}

run() {
  local harness=$1
  mkdir -p "$work/corpus/$harness"
  # -rss_limit_mb: a reader that allocates for a size the input only claims is a finding.
  # -timeout: one input taking 25 s is a hang. Logs go to a file; the tail is shown on failure.
  if ! "$work/fuzz_$harness" "$work/corpus/$harness" "fuzz/seeds/$harness" -max_total_time="$seconds" \
      -rss_limit_mb=2048 -timeout=25 -print_final_stats=1 -artifact_prefix="$work/artifacts/$harness-" \
      > "$work/fuzz_$harness.log" 2>&1; then
    tail -n 60 "$work/fuzz_$harness.log"
    echo "fuzz/run.sh: fuzz_$harness found a failing input, in $work/artifacts/" >&2
    return 1
  fi
  echo "fuzz_$harness: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$work/fuzz_$harness.log"), corpus $(ls "$work/corpus/$harness" | wc -l) files"
}

mkdir -p "$work/artifacts"
# Two at a time: each build and each run uses one core.
status=0
for ((k = 0; k < ${#harnesses[@]}; k += 2)); do
  pair=("${harnesses[@]:k:2}")
  pids=()
  for harness in "${pair[@]}"; do (build "$harness") & pids+=($!); done
  for pid in "${pids[@]}"; do wait "$pid" || exit 1; done
done
for ((k = 0; k < ${#harnesses[@]}; k += 2)); do
  pair=("${harnesses[@]:k:2}")
  pids=()
  for harness in "${pair[@]}"; do (run "$harness") & pids+=($!); done
  for pid in "${pids[@]}"; do wait "$pid" || status=1; done
done
exit $status
