#!/usr/bin/env bash
# seqsim quick start on Debian 12 (as root, or with sudo):
#   bash quickstart.sh demo   install what is missing, build (Release), run seqsim on a generated sequence
#   bash quickstart.sh test   install what is missing, build (Release), run the whole test suite
# Both are idempotent: with nothing changed they only re-check and rebuild nothing.
set -euo pipefail
cd "$(dirname "$0")"

packages=(cmake make g++ pkg-config libeigen3-dev libopenvdb-dev libboost-iostreams-dev libembree-dev
  libopenmesh-dev libtbb-dev libboost-program-options-dev catch2 libspectra-dev libnanoflann-dev
  libfftw3-dev nlohmann-json3-dev libbenchmark-dev libsuitesparse-dev python3-matplotlib python3-numpy
  pybind11-dev python3-dev python3-pytest libjs-three libhnswlib-dev libopenmpi-dev openmpi-bin)
# The tests also open exported animations in real clients: Blender, and the Khronos glTF
# validator (an npm package, installed into build/npm below); and the page of `seqsim view` in
# headless Chromium.
if [ "${1:-demo}" = test ]; then
  packages+=(blender chromium chromium-driver python3-selenium)
  command -v npm > /dev/null || packages+=(nodejs npm)
fi
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  echo "quickstart: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[ -f build/CMakeCache.txt ] || cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

case "${1:-demo}" in
  demo)
    frames=build/demo/run-circle
    if [ ! -f "$frames/frame_0049.obj" ]; then
      ./build/seqsim generate --motion run-circle --frames 50 --vertices 5000 -o "$frames"
    fi
    ./build/seqsim "$frames" -o build/demo/out
    ./build/seqsim eval build/demo/out
    ./build/seqsim plot build/demo/out --frame 0 > /dev/null
    ./build/seqsim view build/demo/out -q
    echo "quickstart: outputs in build/demo/out, plots in build/demo/out/plots (see docs/output-formats.md)"
    echo "quickstart: to explore the run, open file://$(pwd)/build/demo/out/view/index.html in a browser"
    echo "            (or: ./build/seqsim view build/demo/out --serve 8000, then http://127.0.0.1:8000/)"
    ;;
  test)
    if [ ! -d build/npm/node_modules/gltf-validator ]; then
      npm install --no-audit --no-fund --silent --prefix build/npm gltf-validator@2.0.0-dev.3.10 ||
        echo "quickstart: could not install the npm package gltf-validator; its test will be skipped" >&2
    fi
    ctest --test-dir build --output-on-failure -j"$(nproc)"
    ;;
  *)
    echo "usage: bash quickstart.sh demo|test" >&2
    exit 2
    ;;
esac
