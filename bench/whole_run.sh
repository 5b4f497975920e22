#!/usr/bin/env bash
# Whole-run benchmark: wall time, frames/s and peak RSS of `seqsim` on a sequence directory,
# once as it is and once with its frames repeated (streamed on stdin) to N frames, to show
# that memory stays flat. Prints wall time, frames/s, CPU time (user + sys) in all and per
# frame, and peak RSS; on a shared machine CPU time is the steadier number. REPEAT_TO=0 skips
# the repeated run; FIRST=N takes only the first N frames (natural order) of FRAMES_DIR.
#   bash bench/whole_run.sh FRAMES_DIR [REPEAT_TO=1000] [extra seqsim options...]
set -euo pipefail
dir=${1:?usage: whole_run.sh FRAMES_DIR [REPEAT_TO] [options]}
repeat_to=${2:-1000}
shift $(( $# >= 2 ? 2 : 1 ))
seqsim=${SEQSIM:-./build/seqsim}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

measure() {  # label, then the command; prints label, frames, wall s, frames/s, peak RSS MiB
  local label=$1; shift
  /usr/bin/time -f "%e %M %U %S" -o "$out/time" "$@" >/dev/null
  read -r wall rss_kib user sys < "$out/time"
  frames=$(($(wc -l < "$out/run/frames.csv") - 1))
  awk -v l="$label" -v f="$frames" -v w="$wall" -v r="$rss_kib" -v c="$user" -v s="$sys" \
    'BEGIN { printf "%-24s frames %5d  wall %7.2f s  %6.2f frames/s  cpu %7.1f s  %6.3f s/frame  peak RSS %7.1f MiB\n", l, f, w, f / w, c + s, (c + s) / f, r / 1024 }'
}

ls "$dir"/*.obj | sort -V > "$out/list"
if [ -n "${FIRST:-}" ]; then
  head -n "$FIRST" "$out/list" > "$out/first"
  measure "$(basename "$dir") first $FIRST" sh -c "\"$seqsim\" - -o \"$out/run\" -q $* < \"$out/first\""
else
  measure "$(basename "$dir")" "$seqsim" "$dir" -o "$out/run" -q "$@"
fi
[ "$repeat_to" -gt 0 ] || exit 0
: > "$out/repeated"
while [ "$(wc -l < "$out/repeated")" -lt "$repeat_to" ]; do cat "$out/list" >> "$out/repeated"; done
head -n "$repeat_to" "$out/repeated" > "$out/stream"
measure "$(basename "$dir") x$repeat_to" sh -c "\"$seqsim\" - -o \"$out/run\" -q $* < \"$out/stream\""
