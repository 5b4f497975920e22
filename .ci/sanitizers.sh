#!/usr/bin/env bash
# The sanitizer and fuzz jobs of CI, run by .ci/run after the Release build and tests:
#   asan  build everything with -DSEQSIM_SANITIZE=address,undefined, run the whole test suite
#   fuzz  build the libFuzzer harnesses in fuzz/ and run each for FUZZ_SECONDS (default 60)
#   tsan  build Debian's oneTBB source (apt-get source onetbb, the version the project links) with
#         -fsanitize=thread into build-tbb-tsan/ (once), then seqsim with -DSEQSIM_SANITIZE=thread
#         against it, and run the pipeline, descriptors and geometry tests. Without a TSan-built
#         oneTBB, TSan cannot see the fork and join of a parallel_for and reports every value passed
#         into or out of one as a race (docs/reliability.md). Not run by default (its cost, in
#         docs/reliability.md, does not fit CI's 90 minutes beside the others); run it by name.
#     bash .ci/sanitizers.sh [asan] [fuzz] [tsan]     (no argument: asan, then fuzz)
# Each job builds in its own directory (build-asan, build-tsan, build-fuzz) and prints its wall
# time. Installs what it needs on Debian 12 (as root or with sudo). Costs and reasons:
# docs/reliability.md, "Sanitizers and fuzzing in CI".
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(asan fuzz)
cores=$(nproc)

# The project's own dependencies come from quickstart.sh (which .ci/run has already run); the
# GCC sanitizer runtimes come with g++. libFuzzer needs clang and its runtime libraries.
packages=(clang-14 libclang-rt-14-dev)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  echo "sanitizers: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

supp=$PWD/tests/sanitizers
# halt_on_error: the first report fails the test that caused it. The suppression files name
# third-party code only, each entry with its reason. Leaks are checked (a leak fails the test; a
# CLI run that leaks exits 23); lsan.supp holds FFTW's process-lifetime plans.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$supp/ubsan.supp"
export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1:suppressions=$supp/tsan.supp"

# -O2 with line tables (-g1) and NDEBUG: close to the Release code paths; line tables are enough
# for stack traces with file and line. No Python package: an interpreter that is not built with
# the sanitizer cannot load a sanitized module without LD_PRELOAD tricks; its C++ is the
# library's, which the other tests cover.
configure() {
  local dir=$1 sanitize=$2
  [ -f "$dir/CMakeCache.txt" ] || cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DSEQSIM_SANITIZE="$sanitize" \
    -DSEQSIM_BUILD_BENCH=OFF -DSEQSIM_BUILD_PYTHON=OFF > "$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; return 1; }
}

timed() {
  local name=$1 start=$SECONDS
  shift
  echo "sanitizers: $name"
  "$@"
  echo "sanitizers: $name took $((SECONDS - start)) s"
}

asan() {
  configure build-asan address,undefined
  cmake --build build-asan -j"$cores"
  # The page in a browser tests its script, not the sanitised program (tests/app/view_cli_test.cpp
  # runs seqsim view itself): left to the Release suite. (hnswlib's prefetch read past a link
  # list is kept out of instrumented code: src/pipeline/CMakeLists.txt.)
  ctest --test-dir build-asan --output-on-failure -j"$cores" -E "^viewer:|^mpi:"
  # Under mpirun, without leak checks: OpenMPI leaves about 120 KB of its own allocations at
  # exit, in components it has unloaded (no symbols to suppress them by). Memory errors and
  # undefined behaviour still stop the test. The every-descriptor case is left to the Release
  # suite (6.5 minutes under ASan); modes and failures cover every path of the shared run.
  ASAN_OPTIONS="detect_leaks=0" ctest --test-dir build-asan --output-on-failure -R "^mpi: mpirun (modes|failures)"
}

# oneTBB from Debian's source package, built with ThreadSanitizer, installed in build-tbb-tsan/.
tsan_tbb() {
  local prefix=$PWD/build-tbb-tsan
  [ -f "$prefix/lib/cmake/TBB/TBBConfig.cmake" ] && return 0
  local sudo="" src
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  src=$(mktemp -d)
  if ! grep -rqs "^Types:.*deb-src" /etc/apt/sources.list.d/ && ! grep -qs "^deb-src" /etc/apt/sources.list; then
    # The source lines of Debian's own repositories, beside their binary lines.
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | $sudo tee /etc/apt/sources.list.d/seqsim-deb-src.sources > /dev/null
    $sudo apt-get update -qq
  fi
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends dpkg-dev > /dev/null
  (cd "$src" && apt-get source -qq onetbb > /dev/null 2>&1)
  cmake -S "$src"/onetbb-*/ -B "$src/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread -DTBB_TEST=OFF \
    -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF -DCMAKE_INSTALL_PREFIX="$prefix" > "$src/configure.log" 2>&1 || { tail -n 40 "$src/configure.log"; return 1; }
  cmake --build "$src/build" -j"$cores" > "$src/build.log" 2>&1 || { tail -n 40 "$src/build.log"; return 1; }
  cmake --install "$src/build" > /dev/null
  rm -rf "$src"
}

tsan() {
  tsan_tbb
  [ -f build-tsan/CMakeCache.txt ] || cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DSEQSIM_SANITIZE=thread -DSEQSIM_BUILD_BENCH=OFF \
    -DSEQSIM_BUILD_PYTHON=OFF -DCMAKE_PREFIX_PATH="$PWD/build-tbb-tsan" > build-tsan.configure.log 2>&1 ||
    { cat build-tsan.configure.log; return 1; }
  cmake --build build-tsan -j"$cores" --target pipeline_tests descriptors_tests geometry_tests
  ctest --test-dir build-tsan --output-on-failure -j"$cores" -R '^(pipeline|descriptors|geometry):'
}

fuzz() {
  bash fuzz/run.sh "${FUZZ_SECONDS:-60}" build-fuzz
}

for job in "${jobs[@]}"; do
  case $job in
    asan | tsan | fuzz) timed "$job" "$job" ;;
    *) echo "usage: bash .ci/sanitizers.sh [asan] [fuzz] [tsan]" >&2; exit 2 ;;
  esac
done
