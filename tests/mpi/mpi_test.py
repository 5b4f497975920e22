#!/usr/bin/python3
"""mpirun -np P seqsim ... against one process: every output byte for byte (frames.csv without
its timing columns; run.json records timings and the processes), and the failure cases.

Usage: mpi_test.py SEQSIM MPIRUN WORK CASE, CASE one of: every-descriptor (all descriptors,
dense, 2 processes), modes (stdin, two clips, a skipped frame; exact, approximate and dense on 3
processes), failures.
"""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

SEQSIM, MPIRUN, WORK, CASE = sys.argv[1], sys.argv[2], Path(sys.argv[3]), sys.argv[4]
LAUNCH = [MPIRUN, "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
ENV = dict(os.environ, OMPI_MCA_btl="self,vader", OMPI_MCA_rmaps_base_oversubscribe="1")
ENV.pop("CI", None)  # the progress line is asked for below (--progress), not CI's to decide
failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def run(command, stdin=None, expect=0):
    print("$ " + " ".join(str(c) for c in command), flush=True)
    result = subprocess.run([str(c) for c in command], input=stdin, capture_output=True, text=True, env=ENV,
                            timeout=600)
    if result.returncode != expect:
        print(result.stdout + result.stderr)
    check(result.returncode == expect, f"exit status {result.returncode}, expected {expect}")
    return result


def frames_without_timings(path):
    rows = list(csv.reader(open(path)))
    keep = [i for i, name in enumerate(rows[0]) if not name.endswith("_ms")]
    return [[row[i] for i in keep] for row in rows]


def same_outputs(single, shared, processes):
    names = sorted(p.name for p in single.iterdir() if p.is_file())
    check(names == sorted(p.name for p in shared.iterdir() if p.is_file()), f"{shared.name}: the same files ({len(names)})")
    for name in names:
        if name == "run.json":
            continue
        if name == "frames.csv":
            check(frames_without_timings(single / name) == frames_without_timings(shared / name),
                  f"{shared.name}/frames.csv equal but for the timing columns")
            continue
        check((single / name).read_bytes() == (shared / name).read_bytes(), f"{shared.name}/{name} byte for byte")
    a, b = json.load(open(single / "run.json")), json.load(open(shared / "run.json"))
    check(b["processes"] == processes and a["processes"] == 1, f"{shared.name}/run.json records {processes} processes")
    for key in ("frames_total", "frames_ok", "frames_failed", "reference_frame", "reference_length", "clips"):
        check(a[key] == b[key], f"{shared.name}/run.json {key} equal")


def generate(directory, motion, frames, vertices, seed=1):
    run([SEQSIM, "generate", "--motion", motion, "-o", directory, "-n", frames, "--vertices", vertices,
         "--seed", seed])


if WORK.exists():
    shutil.rmtree(WORK)
WORK.mkdir(parents=True)

if CASE == "every-descriptor":
    # Every descriptor, dense, with transitions: run-level preparation (dictionaries, templates,
    # the reference frame) included.
    generate(WORK / "walk", "walk", 14, 1200)
    run([SEQSIM, WORK / "walk", "-o", WORK / "single", "-q", "-j", 2])
    run(LAUNCH + ["-np", 2, SEQSIM, WORK / "walk", "-o", WORK / "shared", "-q", "-j", 1])
    same_outputs(WORK / "single", WORK / "shared", 2)
    state = json.load(open(WORK / "shared" / "run.json"))["communication"]["run_state_bytes"]
    check(state > 0, f"the dictionaries and templates were broadcast ({state} bytes)")

    # The progress line of the whole job on rank 0 (asked for: mpirun's processes never see a terminal).
    result = run(LAUNCH + ["-np", 2, SEQSIM, WORK / "walk", "-o", WORK / "progress", "-d", "d2", "-j", 1, "--progress"])
    check(f"frames {14}/{14}" in result.stderr, "rank 0 draws the progress of both processes' frames")

elif CASE == "modes":
    # Two clips streamed on stdin, one broken frame skipped; exact neighbour lists with the
    # rotation search's bound and the transition candidates; three processes, uneven blocks.
    generate(WORK / "lib" / "run", "run-circle", 23, 1000)
    generate(WORK / "lib" / "jump", "jump", 18, 1000, seed=2)
    broken = WORK / "lib" / "jump" / "frame_0007.obj"
    broken.write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    paths = "".join(f"{p}\n" for clip in ("run", "jump") for p in sorted((WORK / "lib" / clip).glob("*.obj")))
    options = ["-d", "d2,volume-spherical-rotation,spin-image", "--transition-descriptor", "volume-spherical-rotation",
               "--on-error", "skip", "-q"]
    for name, extra in (("exact", ["--neighbors", 4]), ("approximate", ["--neighbors", 4, "--neighbors-approximate", 9]),
                        ("dense", [])):
        run([SEQSIM, "-", "-o", WORK / f"single-{name}", "-j", 2] + options + extra, stdin=paths)
        run(LAUNCH + ["-np", 3, SEQSIM, "-", "-o", WORK / f"shared-{name}", "-j", 1] + options + extra, stdin=paths)
        same_outputs(WORK / f"single-{name}", WORK / f"shared-{name}", 3)
    frames = frames_without_timings(WORK / "shared-exact" / "frames.csv")
    check(sum(row[7] == "failed" for row in frames[1:]) == 1, "the broken frame is recorded as failed")

elif CASE == "failures":
    generate(WORK / "seq", "walk", 12, 1000)
    (WORK / "seq" / "frame_0008.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
    # --on-error fail with the bad frame in the second process's block: the same frames are kept.
    single = run([SEQSIM, WORK / "seq", "-o", WORK / "single", "-d", "d2,shell", "-q"], expect=1)
    shared = run(LAUNCH + ["-np", 2, SEQSIM, WORK / "seq", "-o", WORK / "shared", "-d", "d2,shell", "-q", "-j", 1],
                 expect=1)
    same_outputs(WORK / "single", WORK / "shared", 2)
    check("frame_0008.obj:4: malformed face index" in shared.stderr, "the failed frame's file and line are named")

    # Options are checked on every rank and said once; commands other than a run are refused.
    result = run(LAUNCH + ["-np", 2, SEQSIM, WORK / "seq", "-o", WORK / "x", "--neighbors", -1], expect=2)
    check(result.stderr.count("--neighbors must be") == 1, "a bad option is reported once")
    result = run(LAUNCH + ["-np", 2, SEQSIM, "eval", WORK / "single"], expect=2)
    check(result.stderr.count("only a run") == 1, "seqsim eval under mpirun is refused once")
    result = run(LAUNCH + ["-np", 2, SEQSIM, WORK / "seq", "-o", WORK / "single", "--append"], expect=2)
    check("--append is not available under MPI" in result.stderr, "--append under mpirun is refused")

    # srun without an MPI plugin would start independent runs into one directory: refused.
    env = dict(ENV, SLURM_STEP_NUM_TASKS="2", SLURM_PROCID="0")
    result = subprocess.run([SEQSIM, str(WORK / "seq"), "-o", str(WORK / "srun"), "-d", "d2", "-q"], env=env,
                            capture_output=True, text=True)
    check(result.returncode == 2 and "--mpi=pmix" in result.stderr and not (WORK / "srun").exists(),
          "srun tasks without PMI are refused before anything is written")

    # A process that dies ends the job, and leaves no output file behind, torn or not.
    generate(WORK / "long", "walk", 200, 3000)
    out = WORK / "killed"
    job = subprocess.Popen([str(c) for c in LAUNCH + ["-np", 2, SEQSIM, WORK / "long", "-o", out, "-d",
                                                         "volume-spherical-rotation", "-j", 1, "-q"]],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
    victim = None
    for _ in range(400):  # the process of rank 1, once it has started
        time.sleep(0.05)
        for proc in Path("/proc").iterdir():
            try:
                if (proc.name.isdigit() and str(out).encode() in (proc / "cmdline").read_bytes() and
                        b"OMPI_COMM_WORLD_RANK=1\0" in (proc / "environ").read_bytes()):
                    victim = int(proc.name)
            except OSError:
                pass  # a process that has gone, or is not ours to read
        if victim is not None:
            break
    check(victim is not None, "found the second process")
    if victim is not None:
        time.sleep(1.0)
        os.kill(victim, signal.SIGKILL)
    stdout, stderr = job.communicate(timeout=120)
    print(stderr[-2000:])
    check(job.returncode != 0, f"the job ends with a non-zero status ({job.returncode})")
    left = sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) if out.exists() else []
    check(left == [], f"no output file is left ({left})")
else:
    sys.exit(f"unknown case {CASE}")

print(f"{len(failures)} failed" if failures else "all passed")
sys.exit(1 if failures else 0)
