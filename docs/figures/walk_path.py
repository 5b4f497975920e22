"""Top-down root paths of two playlist.json files of one walk (see walk_path.sh)."""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

floor_json, captured_json, out = sys.argv[1:4]
colours = {"walk": "tab:blue", "run-circle": "tab:orange", "sprint": "tab:green"}
figure, axes = plt.subplots(1, 2, figsize=(11, 5.2))
for ax, path, title in ((axes[0], floor_json, "--align floor (default): each clip continues where the last stood"),
                        (axes[1], captured_json, "--align none: every clip where it was captured")):
    frames = json.load(open(path))["frames"]
    xs = [f["centroid"][0] for f in frames]
    zs = [f["centroid"][2] for f in frames]
    for k in range(1, len(frames)):
        ax.plot(xs[k - 1:k + 1], zs[k - 1:k + 1], color=colours.get(frames[k]["clip"], "k"), lw=1.5)
    hops = [k for k, f in enumerate(frames) if f["via_transition"]]
    ax.scatter([xs[k] for k in hops], [zs[k] for k in hops], s=14, color="red", zorder=3, label="transition")
    ax.scatter([xs[0]], [zs[0]], s=40, marker="s", color="k", zorder=3, label="start")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
for clip, colour in colours.items():
    axes[0].plot([], [], color=colour, label=clip)
axes[0].legend(fontsize=8, loc="best")
figure.suptitle("Surface centroid seen from above, 500 output frames (seqsim path --walk 500, generated run)", fontsize=10)
figure.tight_layout()
figure.savefig(out, dpi=90)
