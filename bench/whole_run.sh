#!/usr/bin/env bash
# Whole-run benchmark: wall time, frames/s and peak RSS of `seqsim` on a sequence directory,
# once as it is and once with its frames repeated (streamed on stdin) to N frames, to show
# that memory stays flat. Prints wall time, frames/s, CPU time (user + sys) and peak RSS;
# on a shared machine CPU time is the steadier number.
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
    'BEGIN { printf "%-24s frames %5d  wall %7.2f s  %6.2f frames/s  cpu %7.1f s  peak RSS %7.1f MiB\n", l, f, w, f / w, c + s, r / 1024 }'
}

measure "$(basename "$dir")" "$seqsim" "$dir" -o "$out/run" -q "$@"
ls "$dir"/*.obj | sort -V > "$out/list"
: > "$out/repeated"
while [ "$(wc -l < "$out/repeated")" -lt "$repeat_to" ]; do cat "$out/list" >> "$out/repeated"; done
head -n "$repeat_to" "$out/repeated" > "$out/stream"
measure "$(basename "$dir") x$repeat_to" sh -c "\"$seqsim\" - -o \"$out/run\" -q $* < \"$out/stream\""
