#!/usr/bin/env python3
"""Plots of a finished seqsim run: similarity curves, distance matrices, ROC curves.

Usage: plot.py RUN_DIR [--frame K] [--descriptor NAME]   (normally through `seqsim plot`)

Writes PNG files (800 x 600 pixels) into RUN_DIR/plots/:
  similarity_<descriptor>_frame<K>.png  distance of matrix row K to every row (the temporal-
                                        sequence paper's Figs. 4 and 5), clip boundaries and the
                                        valleys below the threshold marked
  matrix_<descriptor>.png               the distance matrix as a heat map, transitions marked
  neighbors_<descriptor>.png            a --neighbors run, instead of the matrix: each frame's
                                        listed neighbours, coloured by distance
  roc.png                               ROC curves of every descriptor (after `seqsim eval`)

A --neighbors run has no matrices: `seqsim plot` computes the similarity curve and the
consecutive-frame distances from the feature tables and passes them with --curves FILE.npy
(per descriptor two rows: distances of row K to every row, then of row k to row k + 1).
"""
import argparse
import csv
import json
import os
import sys
import textwrap

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as error:  # a clear message, not a traceback
    sys.stderr.write(
        f"seqsim plot: {error.name or 'matplotlib'} is not installed for {sys.executable}: "
        "apt-get install python3-matplotlib python3-numpy\n")
    sys.exit(3)

FIGSIZE = (8, 6)
DPI = 100
# ROC curves labelled by name; the others are drawn thin and grey (49 labels cover the axes).
ROC_LABELLED = 8
ROC_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:cyan"]


def title(ax, text):
    """A title wrapped to the figure's width, so that long descriptor names are not cut off."""
    ax.set_title(textwrap.fill(text, 72), fontsize=10)


def load_run(directory):
    with open(os.path.join(directory, "run.json")) as f:
        run = json.load(f)
    rows = []
    with open(os.path.join(directory, "frames.csv"), newline="") as f:
        for record in csv.DictReader(f):
            row = int(record["matrix_row"])
            if row >= 0:
                rows.append((row, record.get("clip", "."), int(record.get("frame_in_clip", row))))
    rows.sort()
    transitions = None
    path = os.path.join(directory, "transitions.json")
    if os.path.exists(path):
        with open(path) as f:
            transitions = json.load(f)
    return run, rows, transitions


def clip_boundaries(rows):
    """Matrix rows where a new clip starts, and (middle row, name) for labels."""
    starts, labels = [], []
    for k, (_, clip, _) in enumerate(rows):
        if k == 0 or clip != rows[k - 1][1]:
            starts.append(k)
    for i, start in enumerate(starts):
        end = starts[i + 1] if i + 1 < len(starts) else len(rows)
        labels.append(((start + end - 1) / 2, rows[start][1]))
    return starts, labels


def metric_label(descriptor):
    if descriptor.get("metric") is None:  # fused: a weighted sum of scaled component distances
        return f"{descriptor['name']} distance (weighted sum of scaled distances)"
    return f"{descriptor['metric']} distance ({descriptor['name']} units)"


def relative_threshold(steps, rows, factor):
    """The C++ default rule: factor x median distance between consecutive frames (steps[k]: row k to k + 1)."""
    within = [steps[k] for k in range(len(rows) - 1)
              if rows[k][1] == rows[k + 1][1] and rows[k + 1][2] == rows[k][2] + 1 and not np.isnan(steps[k])]
    return factor * float(np.median(within)) if within else None


def missing_note(matrix):
    """' (N pairs missing)' when the matrix has NaN pairs (frames a descriptor could not describe)."""
    upper = matrix[np.triu_indices(matrix.shape[0], 1)]
    missing = int(np.isnan(upper).sum())
    return f" ({missing} pairs missing)" if missing else ""


def plot_similarity(directory, descriptor, curve, steps, missing, rows, frame, transitions, out):
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    ax.plot(np.arange(len(curve)), curve, color="tab:blue", label=f"distance to frame {frame}")
    factor = transitions["parameters"]["threshold_factor"] if transitions else 1.5
    threshold = relative_threshold(steps, rows, factor)
    if threshold is not None:
        ax.axhline(threshold, color="tab:red", linestyle="--", linewidth=1,
                   label=f"threshold ({factor:g} x median step)")
        # NaN compares false: a frame without a distance is never a valley.
        valleys = [j for j in range(1, len(curve) - 1)
                   if j != frame and curve[j] <= curve[j - 1] and curve[j] <= curve[j + 1] and curve[j] < threshold]
        if valleys:
            ax.plot(valleys, curve[valleys], "v", color="tab:red", label="valleys below threshold")
    starts, labels = clip_boundaries(rows)
    for start in starts[1:]:
        ax.axvline(start - 0.5, color="grey", linewidth=0.8)
    ax.axvline(frame, color="tab:green", linewidth=0.8, label="query frame")
    ax.set_xlabel("frame (matrix row; grey lines separate clips)")
    ax.set_ylabel(metric_label(descriptor))
    clip, in_clip = rows[frame][1], rows[frame][2]
    title(ax, f"Similarity curve: {descriptor['name']}, query {os.path.basename(clip)} frame {in_clip}" + missing)
    ax.legend(loc="upper right")
    ax.set_xlim(0, len(curve) - 1)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_matrix(descriptor, matrix, rows, transitions, out):
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    image = ax.imshow(matrix, cmap="viridis", origin="upper", interpolation="nearest")
    fig.colorbar(image, ax=ax, label=metric_label(descriptor))
    if transitions and transitions["transitions"]:
        kept = [t for t in transitions["transitions"] if t["in_graph"]]
        dropped = [t for t in transitions["transitions"] if not t["in_graph"]]
        if kept:
            ax.plot([t["to_row"] for t in kept], [t["from_row"] for t in kept], "o", markersize=5,
                    markerfacecolor="none", markeredgecolor="red", label="transition in motion graph")
        if dropped:
            ax.plot([t["to_row"] for t in dropped], [t["from_row"] for t in dropped], "x", markersize=4,
                    color="orange", label="transition pruned")
        ax.legend(loc="upper right", fontsize=8)
    starts, _ = clip_boundaries(rows)
    for start in starts[1:]:
        ax.axhline(start - 0.5, color="white", linewidth=0.8)
        ax.axvline(start - 0.5, color="white", linewidth=0.8)
    ax.set_xlabel("frame (matrix row)")
    ax.set_ylabel("frame (matrix row)")
    driver = ", ".join(d["name"] for d in transitions["descriptors"]) if transitions else "none"
    title(ax, f"Distance matrix: {descriptor['name']} (transitions found with {driver})" + missing_note(matrix))
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_neighbors(directory, descriptor, rows, transitions, out):
    """A --neighbors run's lists: a point at (listed row, row) per entry, coloured by distance."""
    listed = np.load(os.path.join(directory, descriptor["neighbors"]))
    distances = np.load(os.path.join(directory, descriptor["neighbor_distances"]))
    frame_rows, columns = np.nonzero(listed >= 0)
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    size = max(0.5, min(8.0, 4000.0 / max(1, len(rows))))
    points = ax.scatter(listed[frame_rows, columns], frame_rows, c=distances[frame_rows, columns], s=size,
                        cmap="viridis_r", marker="s", linewidths=0)
    fig.colorbar(points, ax=ax, label=metric_label(descriptor))
    if transitions and transitions["transitions"]:
        kept = [t for t in transitions["transitions"] if t["in_graph"]]
        if kept:
            ax.plot([t["to_row"] for t in kept], [t["from_row"] for t in kept], "o", markersize=5,
                    markerfacecolor="none", markeredgecolor="red", label="transition in motion graph")
            ax.legend(loc="upper right", fontsize=8)
    starts, _ = clip_boundaries(rows)
    for start in starts[1:]:
        ax.axhline(start - 0.5, color="grey", linewidth=0.8)
        ax.axvline(start - 0.5, color="grey", linewidth=0.8)
    ax.set_xlim(-0.5, len(rows) - 0.5)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xlabel("listed neighbour (matrix row)")
    ax.set_ylabel("frame (matrix row)")
    title(ax, f"Nearest neighbours: each frame's {listed.shape[1]} nearest frames by {descriptor['name']}")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def plot_roc(directory, run, out):
    curves = []
    for descriptor in run["descriptors"]:
        path = os.path.join(directory, "roc", descriptor["name"] + ".csv")
        if not os.path.exists(path):
            continue
        with open(path, newline="") as f:
            points = [(float(r["fpr"]), float(r["tpr"])) for r in csv.DictReader(f)]
        if not points:
            continue
        points.sort()
        fpr = np.array([p[0] for p in points])
        tpr = np.array([p[1] for p in points])
        auc = float(np.sum(np.diff(fpr) * (tpr[1:] + tpr[:-1]) / 2))
        curves.append((auc, descriptor["name"], fpr, tpr))
    if not curves:
        return False
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    # Best first: the ROC_LABELLED best by AUC in colour with their names, the rest grey.
    curves.sort(key=lambda c: (-c[0], c[1]))
    others = curves[ROC_LABELLED:]
    for k, (auc, name, fpr, tpr) in enumerate(reversed(others)):
        ax.plot(fpr, tpr, color="0.75", linewidth=0.7,
                label=f"{len(others)} others (AUC {others[-1][0]:.3f} to {others[0][0]:.3f})" if k == 0 else None)
    for (auc, name, fpr, tpr), colour in zip(curves[:ROC_LABELLED], ROC_COLOURS):
        ax.plot(fpr, tpr, linewidth=1.4, color=colour, label=f"{name} (AUC {auc:.3f})")
    ax.plot([0, 1], [0, 1], color="grey", linestyle=":", linewidth=1, label="chance")
    ax.set_xlabel("false positive rate FPR = fs / (fs + td)")
    ax.set_ylabel("true positive rate TPR = ts / (ts + fd)")
    title(ax, "ROC against the Hausdorff ground truth" +
          (f" (the {ROC_LABELLED} best of {len(curves)} descriptors by AUC named)" if others else ""))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.02)
    # Best first in the legend too.
    handles, labels = ax.get_legend_handles_labels()
    order = list(range(1 if others else 0, len(labels))) + ([0] if others else [])
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directory")
    parser.add_argument("--frame", type=int, default=0, help="matrix row of the similarity-curve query")
    parser.add_argument("--descriptor", default=None, help="only this descriptor (default: all)")
    parser.add_argument("--curves", default=None, help="a --neighbors run: the curves seqsim plot computed")
    args = parser.parse_args()
    try:
        run, rows, transitions = load_run(args.directory)
    except (OSError, ValueError, KeyError) as error:
        sys.stderr.write(f"seqsim plot: cannot read the run in {args.directory}: {error}\n")
        return 1
    if not rows:
        sys.stderr.write(f"seqsim plot: {args.directory} has no frames with a matrix row\n")
        return 1
    if not 0 <= args.frame < len(rows):
        sys.stderr.write(f"seqsim plot: --frame {args.frame} is outside 0..{len(rows) - 1}\n")
        return 2
    descriptors = [d for d in run["descriptors"] if args.descriptor in (None, d["name"])]
    if not descriptors:
        sys.stderr.write(f"seqsim plot: the run has no descriptor {args.descriptor}\n")
        return 2
    curves = None
    if run.get("neighbors"):
        if args.curves is None:
            sys.stderr.write(f"seqsim plot: the run in {args.directory} has neighbour lists (--neighbors "
                             f"{run['neighbors']}), not dense matrices: plot it with seqsim plot, which computes "
                             "its similarity curves from the feature tables\n")
            return 2
        curves = np.load(args.curves)
        if curves.shape != (2 * len(descriptors), len(rows)):
            sys.stderr.write(f"seqsim plot: {args.curves} is {curves.shape}, not {2 * len(descriptors)} x {len(rows)}\n")
            return 1
    plots = os.path.join(args.directory, "plots")
    os.makedirs(plots, exist_ok=True)
    written = []

    def save(name, draw, *draw_args):
        # Atomic like every seqsim output: draw to a temporary name, then rename.
        final = os.path.join(plots, name)
        temporary = os.path.join(plots, f".{name}.tmp.{os.getpid()}.png")
        if draw(*draw_args, temporary) is False:
            return
        os.replace(temporary, final)
        written.append(final)

    for k, descriptor in enumerate(descriptors):
        name = descriptor["name"]
        if curves is not None:
            curve, steps = curves[2 * k], curves[2 * k + 1]
            missing = int(np.isnan(np.delete(curve, args.frame)).sum())
            note = f" ({missing} frames without a distance)" if missing else ""
            save(f"similarity_{name}_frame{args.frame}.png", plot_similarity, args.directory, descriptor, curve, steps,
                 note, rows, args.frame, transitions)
            save(f"neighbors_{name}.png", plot_neighbors, args.directory, descriptor, rows, transitions)
            continue
        matrix = np.load(os.path.join(args.directory, descriptor["matrix"]))
        steps = np.array([matrix[j, j + 1] for j in range(len(rows) - 1)] + [np.nan])
        save(f"similarity_{name}_frame{args.frame}.png", plot_similarity, args.directory, descriptor, matrix[args.frame],
             steps, missing_note(matrix), rows, args.frame, transitions)
        save(f"matrix_{name}.png", plot_matrix, descriptor, matrix, rows, transitions)
    save("roc.png", plot_roc, args.directory, run)
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
