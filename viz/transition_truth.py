#!/usr/bin/env python3
"""How many of a run's transitions join truly similar frames (after `seqsim eval`).

Usage: transition_truth.py RUN_DIR
A transition i -> j is counted as truly similar when the registered Hausdorff distance of
frames i and j (groundtruth.npy) is below the evaluation's threshold (eval.json).
"""
import json
import os
import sys

import numpy as np


def main():
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    directory = sys.argv[1]
    try:
        with open(os.path.join(directory, "eval.json")) as f:
            threshold = json.load(f)["groundtruth"]["threshold"]
        with open(os.path.join(directory, "transitions.json")) as f:
            transitions = json.load(f)
        truth = np.load(os.path.join(directory, "groundtruth.npy"))
    except (OSError, KeyError, ValueError) as error:
        sys.stderr.write(f"transition_truth: {directory}: {error} (run seqsim eval first)\n")
        return 1
    listed = transitions["transitions"]
    in_graph = [t for t in listed if t["in_graph"]]
    similar = [t for t in listed if truth[t["from_row"], t["to_row"]] < threshold]
    similar_in_graph = [t for t in in_graph if truth[t["from_row"], t["to_row"]] < threshold]
    driver = "+".join(d["name"] for d in transitions["descriptors"])
    print(f"{directory}: {len(listed)} transitions by {driver}, {len(similar)} truly similar "
          f"(Hausdorff < {threshold:.4g}); in the pruned graph {len(in_graph)}, {len(similar_in_graph)} truly similar")
    return 0


if __name__ == "__main__":
    sys.exit(main())
