#!/usr/bin/env bash
# Export benchmark: wall time, output frames/s and peak RSS of `seqsim path --walk N --export`
# in each format, on a finished run directory (its frames are read back from their files).
#   bash bench/export.sh RUN_DIR [WALK_FRAMES=500]
set -euo pipefail
run=${1:?usage: export.sh RUN_DIR [WALK_FRAMES]}
frames=${2:-500}
seqsim=${SEQSIM:-./build/seqsim}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for target in walk.pc2 walk.mdd walk.glb walk-obj none; do
  export_option=(--export "$out/$target")
  [ "$target" = none ] && export_option=()
  /usr/bin/time -f "%e %M" -o "$out/time" "$seqsim" path "$run" --walk "$frames" --name "bench-playlist" -q "${export_option[@]}"
  read -r wall rss_kib < "$out/time"
  size=$(du -sm "$out/$target" 2>/dev/null | cut -f1 || echo 0)
  awk -v t="$target" -v f="$frames" -v w="$wall" -v r="$rss_kib" -v s="${size:-0}" \
    'BEGIN { printf "%-10s %6d frames  wall %6.2f s  %7.1f frames/s  peak RSS %6.1f MiB  output %5d MiB\n", t, f, w, f / w, r / 1024, s }'
done
rm -f "$run/bench-playlist.csv" "$run/bench-playlist.json"
