#!/usr/bin/env bash
# Installs the built seqsim into a temporary prefix and builds and runs a consumer project
# that finds it with find_package(seqsim).
#   install_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work.configure.log" 2>&1 || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
"$work/consumer/consumer"
test -x "$work/prefix/bin/seqsim"
"$work/prefix/bin/seqsim" --version
test -f "$work/prefix/share/seqsim/viz/plot.py"
