"""Per-call cost of seqsim.describe() from Python against the same work in C++.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py
    ./build/bench/seqsim_bench --benchmark_filter=describe_first_frame

Both describe frame 0 of the generated walk at 10,000 vertices with d2 (the C++ benchmark
describe_first_frame does what describe() does after converting its arrays); the difference
is the binding's overhead: array checks and copies, the descriptor made from its name, the
result array. Prints the median and the spread over REPEATS calls.
"""
import os
import statistics
import time

import seqsim

REPEATS = int(os.environ.get("REPEATS", "40"))
V, F = seqsim.generate("walk", frames=1, vertices=10000)[0]
seqsim.describe("d2", V, F)  # warm up
times = []
for _ in range(REPEATS):
    start = time.perf_counter()
    seqsim.describe("d2", V, F)
    times.append((time.perf_counter() - start) * 1e3)
times.sort()
print(f"seqsim.describe('d2', ...) on {V.shape[0]} vertices: median {statistics.median(times):.3f} ms, "
      f"fastest {times[0]:.3f} ms, slowest {times[-1]:.3f} ms over {REPEATS} calls")
