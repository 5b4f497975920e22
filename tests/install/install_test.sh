#!/usr/bin/env bash
# Installs the built seqsim into a temporary prefix and builds and runs a consumer project
# that finds it with find_package(seqsim). The consumer also compiles one source that includes
# every installed header: installed headers may include only each other and the public
# dependencies (Eigen, TBB), and no two may define the same name.
#   install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
include=$work/prefix/include
# The private dependencies are not in seqsimConfig.cmake, so no installed header may need them.
private='#include *[<"](nanoflann|fftw3|Spectra/|embree3/|openvdb/|OpenMesh/|cholmod|suitesparse/|nlohmann/|boost/|CGAL/|hnswlib/)'
if grep -rnE "$private" "$include"; then
  echo "install_test: an installed header includes a private dependency (above): make the header" \
    "private (src/<module>/, next to its .cpp) or declare the dependency in seqsimConfig.cmake.in" >&2
  exit 1
fi
mkdir -p "$work/headers"
(cd "$include" && find seqsim -name '*.hpp' | sort | sed 's/.*/#include "&"/') > "$work/headers/all_headers.cpp"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DSEQSIM_ALL_HEADERS="$work/headers/all_headers.cpp" \
  > "$work.configure.log" 2>&1 || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
"$work/consumer/consumer"
test -x "$work/prefix/bin/seqsim"
"$work/prefix/bin/seqsim" --version
test -f "$work/prefix/share/seqsim/viz/plot.py"
# The definitions are installed to copy from; the program has the built-in ones embedded, so it
# generates from any directory, and reads an installed file given as a path.
test -f "$work/prefix/share/seqsim/sequences/README.md"
test -f "$work/prefix/share/seqsim/sequences/clips/demo.clips"
(cd / && "$work/prefix/bin/seqsim" generate --list | grep -q "^  run-circle: ")
(cd / && "$work/prefix/bin/seqsim" generate --motion walk --frames 1 --vertices 1000 -q -o "$work/generated/walk")
(cd / && "$work/prefix/bin/seqsim" generate --motion "$work/prefix/share/seqsim/sequences/motions/walk.motion" \
  --body "$work/prefix/share/seqsim/sequences/bodies/default.body" --frames 1 --vertices 1000 -q -o "$work/generated/walk-file")
cmp "$work/generated/walk/frame_0000.obj" "$work/generated/walk-file/frame_0000.obj"
