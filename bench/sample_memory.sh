#!/usr/bin/env bash
# Samples a running seqsim's memory while it goes, so that one long run gives the peak RSS at
# several sizes: every INTERVAL seconds, one line of seconds since the start, the rows written
# to a feature table so far (its temporary file's size: the 128-byte header, then rows of
# DIMENSION float32), VmRSS and VmHWM (the peak so far) in MiB. Ends when the process does.
#   bash bench/sample_memory.sh PID OUTPUT_DIR DESCRIPTOR DIMENSION [INTERVAL=10]
# e.g. beside `bash bench/scale.sh 100000 d2,volume-spherical-rotation ...`:
#   bash bench/sample_memory.sh "$(pgrep -n -x seqsim)" /tmp/seqsim-scale/run-... volume-spherical-rotation 96410
set -euo pipefail
pid=${1:?usage: sample_memory.sh PID OUTPUT_DIR DESCRIPTOR DIMENSION [INTERVAL]}
out=${2:?}
descriptor=${3:?}
dimension=${4:?}
interval=${5:-10}
start=$(date +%s)
echo "seconds rows rss_mib peak_rss_mib"
while [ -r "/proc/$pid/status" ]; do
  rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  hwm=$(awk '/^VmHWM:/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
  [ -n "$rss" ] || break
  # The temporary table while the run goes; the final one once it is renamed.
  table=$(find "$out" -maxdepth 1 \( -name ".$descriptor.features.npy.tmp.*" -o -name "$descriptor.features.npy" \) \
    -printf '%s\n' 2>/dev/null | awk 'NR == 1' || true)
  rows=$(( ${table:-128} > 128 ? (${table:-128} - 128) / (4 * dimension) : 0 ))
  echo "$(( $(date +%s) - start )) $rows $(( rss / 1024 )) $(( hwm / 1024 ))"
  sleep "$interval"
done
