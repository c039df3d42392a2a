#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Runs the closed-loop simulator (tileservo, mavlinkcamera and open loop), plots the target's
# deviation from the centre over time and keeps a still of the simulated view with the overlay.
# Usage: tools/closed-loop-plot.py BUILD_ROOT OUT_DIR   (docs/images for the docs)
import csv
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FPS = 25
TILE_W, TILE_H = 360 / 15, 288 / 15  # the central 3x3 tiles: +-1.5 tiles each way


def run(build, out, mode, still=None):
    path = os.path.join(out, f"closed-loop-{mode}.csv")
    args = [os.path.join(build, "examples", "closed-loop-sim"), "--mode", mode, "--csv", path]
    if still:
        args += ["--still", still, "--still-frame", "150"]
    env = dict(os.environ, GST_PLUGIN_PATH=os.path.join(build, "gst"))
    result = subprocess.run(args, env=env, check=True, capture_output=True, text=True, timeout=300)
    print(result.stdout.strip())
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    os.unlink(path)
    return rows


def main():
    build, out = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    os.makedirs(out, exist_ok=True)
    runs = {
        "closed loop, tileservo tile bytes on a pty": run(
            build, out, "tileservo", os.path.join(out, "closed-loop-still.jpg")),
        "closed loop, mavlinkcamera status over UDP": run(build, out, "mavlink"),
        "open loop (no commands)": run(build, out, "open"),
    }
    fig = plot(runs)
    fig.savefig(os.path.join(out, "closed-loop.png"), dpi=90)
    print(f"wrote {out}/closed-loop.png and {out}/closed-loop-still.jpg")
    cut = cut_curves(fig)
    if cut:
        print("curves cut off their axis: " + "; ".join(cut))
        return 1
    return 0


def cut_curves(fig):
    """The curves that leave their axis's y range (before: the open loop, at +-200 px)."""
    cut = []
    for ax in fig.axes:
        low, high = ax.get_ylim()
        for line in ax.get_lines():
            ys = [float(y) for y in line.get_ydata()]
            if ys and (min(ys) < low or max(ys) > high):
                cut.append(f"{ax.get_ylabel()}: {line.get_label()} spans {min(ys):.0f}..{max(ys):.0f}")
    return cut


def y_limit(runs, key):
    """Half the y range: every curve in full (the open loop drifts far off the view), and at
    least 200 px so that the closed loops' small deviations keep their scale."""
    peak = max(abs(float(r[key])) for rows in runs.values() for r in rows)
    return max(200.0, 1.08 * peak)


def plot(runs):
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for ax, key, half, label in ((axes[0], "dx", 1.5 * TILE_W, "horizontal"),
                                 (axes[1], "dy", 1.5 * TILE_H, "vertical")):
        ax.axhspan(-half, half, color="0.9", label="central 3x3 tiles")
        for (name, rows), style in zip(runs.items(), ("-", "--", ":")):
            t = [int(r["frame"]) / FPS for r in rows]
            ax.plot(t, [float(r[key]) for r in rows], style, label=name)
        ax.set_ylabel(f"{label} deviation (px)")
        limit = y_limit(runs, key)
        ax.set_ylim(-limit, limit)
        ax.axvline(1.0, color="0.6", linewidth=0.8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left")
    axes[1].set_xlabel("time (s) at 25 frames/s; the vertical line marks the first second")
    fig.suptitle("Target deviation from the image centre, 360x288 view, latency 2 frames")
    fig.tight_layout()
    return fig


if __name__ == "__main__":
    sys.exit(main())
