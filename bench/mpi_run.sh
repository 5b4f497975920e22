#!/usr/bin/env bash
# One process with P threads against `mpirun -np P` processes of one thread each, on the same
# frames: wall time, CPU time, peak RSS (the largest process), whether every output is the same
# (frames.csv without its timing columns; run.json aside), and the bytes the processes sent
# each other (run.json "communication") against the model of docs/scaling.md.
#   bash bench/mpi_run.sh FRAMES_DIR [P=2] [extra seqsim options...]
set -euo pipefail
dir=${1:?usage: mpi_run.sh FRAMES_DIR [P] [options]}
ranks=${2:-2}
shift $(( $# >= 2 ? 2 : 1 ))
seqsim=${SEQSIM:-./build/seqsim}
launch=(mpirun --oversubscribe)
[ "$(id -u)" -ne 0 ] || launch+=(--allow-run-as-root)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

measure() {  # label, then the command
  local label=$1; shift
  /usr/bin/time -f "%e %M %U %S" -o "$out/time" "$@" >/dev/null
  read -r wall rss_kib user sys < "$out/time"
  awk -v l="$label" -v w="$wall" -v r="$rss_kib" -v c="$user" -v s="$sys" \
    'BEGIN { printf "%-36s wall %8.2f s  cpu %8.1f s  peak RSS %7.1f MiB\n", l, w, c + s, r / 1024 }'
}

measure "one process, $ranks threads" "$seqsim" "$dir" -o "$out/single" -q -j "$ranks" "$@"
measure "mpirun -np $ranks, 1 thread each" "${launch[@]}" -np "$ranks" "$seqsim" "$dir" -o "$out/shared" -q -j 1 "$@"

/usr/bin/python3 - "$out/single" "$out/shared" <<'EOF'
import csv, json, sys
from pathlib import Path
import numpy as np
single, shared = Path(sys.argv[1]), Path(sys.argv[2])
def frames(p):
    rows = list(csv.reader(open(p)))
    keep = [i for i, name in enumerate(rows[0]) if not name.endswith("_ms")]
    return [[r[i] for i in keep] for r in rows]
names = sorted(p.name for p in single.iterdir() if p.is_file() and p.name != "run.json")
different = [n for n in names if not (shared / n).exists() or
             (frames(single / n) != frames(shared / n) if n == "frames.csv"
              else (single / n).read_bytes() != (shared / n).read_bytes())]
print(f"outputs: {len(names) - len(different)} of {len(names)} files the same" +
      (f"; different: {' '.join(different)}" if different else " (byte for byte; frames.csv without timings)"))
for label, d in (("one process", single), ("mpirun", shared)):
    t = json.load(open(d / "run.json"))["timings"]
    print(f"{label}: wall {t['wall_seconds']:.2f} s in the run, of which {t['similarity_seconds']:.2f} s after the "
          "frames were described (one process: its serial last stage; mpirun: rank 0's exchange and distances)")
csv_rows = list(csv.DictReader(open(single / "frames.csv")))
described = sum(float(v) for r in csv_rows for k, v in r.items() if k.endswith("_ms") and k != "read_ms" and v)
print(f"one process: descriptors {described / 1000:.1f} s of CPU in all, {described / 1000 / len(csv_rows):.3f} s a frame")
run = json.load(open(shared / "run.json"))
sent, P = run["communication"], run["processes"]
N = run["frames_total"]
rows = run["frames_ok"]
dims = {p.name[:-len(".features.npy")]: np.load(p, mmap_mode="r").shape[1] for p in shared.glob("*.features.npy")}
# The model: each rank's frames are broadcast to the P - 1 others once (counted once here):
# per frame, its record (about 150 bytes and its path, clip and messages) and per descriptor
# 4 D + 8 bytes; dense results, 4 bytes a pair of the bands of ranks 1..P-1; lists, 8 K a row.
vectors = sum(4 * d + 8 for d in dims.values()) * N
k = run["neighbors"]
if k:
    # the lists of each descriptor and the transition descriptor's candidates outside the band
    lists = len(dims) + len(list(shared.glob("*.transition_candidates.npy")))
    results = 8 * k * (rows - rows // P) * lists
else:
    band0 = round(rows * (1 / P) ** 0.5)
    results = 4 * (rows * (rows - 1) // 2 - band0 * (band0 - 1) // 2) * len(dims)
print(f"sent: frame list {sent['frame_list_bytes'] / 2**20:.2f} MiB, run-level products "
      f"{sent['run_state_bytes'] / 2**20:.2f} MiB, frames {sent['frame_bytes'] / 2**20:.2f} MiB "
      f"(model, vectors alone: {vectors / 2**20:.2f} MiB), results to rank 0 {sent['result_bytes'] / 2**20:.2f} MiB "
      f"(model: {results / 2**20:.2f} MiB); {N} frames, {len(dims)} descriptors, {P} processes")
EOF
