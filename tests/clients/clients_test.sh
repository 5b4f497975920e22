#!/usr/bin/env bash
# Real clients of seqsim's exports: Blender (blender_check.py) or the Khronos glTF validator
# (gltf_validate.js) on a playlist of a generated walk and on a run's own frames.
#   clients_test.sh blender|gltf-validator SEQSIM SOURCE_DIR WORK_DIR NODE_MODULES
# Exit 77 (skipped) when the client is not installed; `bash quickstart.sh test` installs both.
set -euo pipefail
client=$1 seqsim=$2 source=$3 work=$4 node_modules=$5
here="$source/tests/clients"

case "$client" in
  blender)
    if ! command -v blender > /dev/null; then
      echo "clients_test: SKIPPED: blender is not installed (apt-get install blender; bash quickstart.sh test does)"
      exit 77
    fi ;;
  gltf-validator)
    if ! command -v node > /dev/null || [ ! -d "$node_modules/gltf-validator" ]; then
      echo "clients_test: SKIPPED: node or the npm package gltf-validator is missing from $node_modules" \
           "(bash quickstart.sh test installs it)"
      exit 77
    fi ;;
  *) echo "usage: clients_test.sh blender|gltf-validator SEQSIM SOURCE_DIR WORK_DIR NODE_MODULES" >&2; exit 2 ;;
esac

rm -rf "$work"
mkdir -p "$work"
cd "$work"
# A straight walk of 5 exact gait cycles; template-frame-shepard finds its same-phase transitions.
"$seqsim" generate --motion walk --frames 60 --vertices 1500 -o walk -q
"$seqsim" walk -o run -d template-frame-shepard -q
# 120 frames: the walk takes a transition before the middle frame, so placement matters.
for target in walk.pc2 walk.mdd walk.glb walk-obj; do
  "$seqsim" path run --walk 120 --export "$target" -q
done

case "$client" in
  blender)
    blender -b --factory-startup --python "$here/blender_check.py" -- \
      walk.obj walk.pc2 walk.mdd walk.glb walk-obj 25 2>&1 | grep -E "^blender_check|Error|rror:" ;
    exit "${PIPESTATUS[0]}" ;;
  gltf-validator)
    # Also frames of two topologies (one node per frame) and a run's own frames.
    "$seqsim" generate --motion walk --frames 12 --vertices 1000 -o coarse -q
    "$seqsim" walk coarse -o mixed -d d2 --param d2.samples=100000 -q
    "$seqsim" export mixed -o mixed.glb -q
    "$seqsim" export run -o capture.glb --frames 0-9 -q
    NODE_PATH="$node_modules" node "$here/gltf_validate.js" walk.glb mixed.glb capture.glb ;;
esac
