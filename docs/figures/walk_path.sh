#!/usr/bin/env bash
# Makes docs/figures/walk-path.png: the top-down path of a 500-frame random walk through a
# generated three-clip run (walk, run-circle, sprint), placed on the floor (the default,
# --align floor) and as captured (--align none).
#   bash docs/figures/walk_path.sh [path/to/seqsim] [work directory]
set -euo pipefail
seqsim=$(realpath "${1:-./build/seqsim}")
work=${2:-$(mktemp -d)}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
cd "$work"
for motion in walk run-circle sprint; do
  "$seqsim" generate --motion "$motion" --frames 75 --vertices 1500 -o "$motion" -q
done
"$seqsim" walk run-circle sprint -o run -d template-frame-shepard -q
"$seqsim" path run --walk 500 --seed 1 --export floor.pc2 --name floor -q
"$seqsim" path run --walk 500 --seed 1 --export captured.pc2 --name captured --align none -q
/usr/bin/python3 "$here/walk_path.py" run/floor.json run/captured.json "$here/walk-path.png"
