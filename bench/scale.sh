#!/usr/bin/env bash
# Scale benchmark of the neighbour mode: generates a motion library of FRAMES frames (clips of
# CLIP_FRAMES frames at VERTICES vertices, seqsim generate --clips), runs
# `seqsim LIBRARY/* --neighbors K -d DESCRIPTORS` on it and prints wall time, frames/s, CPU
# time, peak RSS and the share of the wall time in the neighbour search (run.json
# timings.similarity_seconds). The library is kept in WORK (reused when it has the frames).
#   bash bench/scale.sh FRAMES [DESCRIPTORS=d2] [K=20] [WORK=/tmp/seqsim-scale] [extra seqsim options...]
# Environment: CLIP_FRAMES (1000), VERTICES (1000), SEQSIM (./build/seqsim).
set -euo pipefail
frames=${1:?usage: scale.sh FRAMES [DESCRIPTORS] [K] [WORK] [options]}
descriptors=${2:-d2}
k=${3:-20}
work=${4:-/tmp/seqsim-scale}
shift $(( $# >= 4 ? 4 : $# ))
seqsim=${SEQSIM:-./build/seqsim}
clip_frames=${CLIP_FRAMES:-1000}
vertices=${VERTICES:-1000}
clips=$(( (frames + clip_frames - 1) / clip_frames ))
library="$work/library-$clips-x-$clip_frames-v$vertices"
# A larger library of the same clips serves too: its first clips are these, byte for byte.
for bigger in "$work"/library-*-x-"$clip_frames"-v"$vertices"; do
  n=${bigger#"$work"/library-}; n=${n%%-*}
  if [ -f "$bigger/.complete" ] && [ "$n" -ge "$clips" ]; then library=$bigger; break; fi
done
if [ ! -f "$library/.complete" ]; then
  rm -rf "$library"
  "$seqsim" generate --clips "$clips" -n "$clip_frames" --vertices "$vertices" -o "$library" -q
  touch "$library/.complete"
fi
out="$work/run-$frames-$descriptors-k$k"
rm -rf "$out"
# The first FRAMES frames of the library, clip by clip, on standard input.
# (awk reads to the end: head would stop sort with SIGPIPE, which pipefail reports as a failure.)
find "$library" -name 'frame_*.obj' | sort | awk -v n="$frames" 'NR <= n' > "$work/list"
/usr/bin/time -f "%e %M %U %S" -o "$work/time" sh -c "\"$seqsim\" - -o \"$out\" -q -d \"$descriptors\" --neighbors $k --no-transitions $* < \"$work/list\""
read -r wall rss_kib user sys < "$work/time"
search=$(sed -n 's/.*"similarity_seconds": \([0-9.e+-]*\).*/\1/p' "$out/run.json" | head -n 1)
awk -v n="$frames" -v d="$descriptors" -v w="$wall" -v r="$rss_kib" -v c="$user" -v s="$sys" -v q="$search" \
  'BEGIN { printf "%-28s frames %7d  wall %8.1f s  %7.1f frames/s  cpu %8.1f s  peak RSS %8.1f MiB  search %5.1f%% of wall\n", d, n, w, n / w, c + s, r / 1024, 100 * q / w }'
