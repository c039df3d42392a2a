#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Draws chtbench's plots and markdown tables from its results.json (matplotlib, Debian's
# python3-matplotlib). Usage: bench/plots.py out/bench/results.json [--docs]
#   --docs  also copies the plots to docs/images/bench-*.png and puts the tables into
#           docs/benchmarks.md between its "bench:begin" and "bench:end" markers.
import argparse
import json
import math
import os
import re
import shutil
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

GST_PATHS = ["rgb", "i420", "nv12", "h264"]
MARKERS = {"imread": "o", "rgb": "s", "i420": "^", "nv12": "v", "h264": "D"}


def f3(v):
    """The one rounding used by the tables and the legends."""
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.3f}"


def fms(v):
    if v is None:
        return "-"
    return f"{v:.3g}" if v < 10 else f"{v:.1f}"


def colours(trackers):
    cmap = plt.get_cmap("tab10")
    return {t: cmap(i % 10) for i, t in enumerate(trackers)}


def is_ours(d, t):
    return d["tracker_elements"].get(t, "").startswith("colorhisttrack")


def save(fig, path, written):
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


def curves(d, name, s, out, written, key, xlabel, xs, title, fmt_label):
    paths = [p for p in d["paths"] if p in s["summary"]]
    col = colours(d["trackers"])
    ncols = min(3, len(paths))
    nrows = (len(paths) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.4 * ncols, 4.0 * nrows), sharey=True,
                             squeeze=False)
    for ax in axes.flat[len(paths):]:
        ax.set_visible(False)
    for ax, p in zip(axes.flat, paths):
        for t in d["trackers"]:
            r = s["summary"][p].get(t)
            if not r:
                continue
            ax.plot(xs, r[key], color=col[t], lw=2.4 if is_ours(d, t) else 1.5,
                    label=fmt_label(t, r))
        ax.set_title(p)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
        ax.set_ylim(0, 1.02)
        ax.legend(fontsize=8, loc="lower left" if key == "success" else "lower right")
    for row in axes:
        row[0].set_ylabel("success rate" if key == "success" else "precision")
    fig.suptitle(f"{name}: {title}")
    fig.tight_layout()
    save(fig, os.path.join(out, f"bench-{name}-{key}.png"), written)


def speed_accuracy(d, name, s, out, written):
    col = colours(d["trackers"])
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for p in d["paths"]:
        for t in d["trackers"]:
            r = s["summary"].get(p, {}).get(t)
            if not r:
                continue
            ax.scatter(r["ms"]["median"], r["auc"], color=col[t], marker=MARKERS.get(p, "o"),
                       s=60, edgecolor="black", linewidth=0.5)
    # Two legends: colour = tracker, marker = path (no labels on the points, so none overlap).
    from matplotlib.lines import Line2D
    th = [Line2D([], [], color=col[t], marker="o", ls="", label=t) for t in d["trackers"]]
    ph = [Line2D([], [], color="grey", marker=MARKERS.get(p, "o"), ls="", label=p)
          for p in d["paths"]]
    leg = ax.legend(handles=th, title="tracker", loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.add_artist(leg)
    ax.legend(handles=ph, title="path", loc="lower left", bbox_to_anchor=(1.01, 0))
    ax.set_xscale("log")
    ax.set_xlabel("median element time per frame (ms, log scale)")
    ax.set_ylabel("mean success AUC")
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3, which="both")
    ax.set_title(f"{name}: speed against accuracy")
    save(fig, os.path.join(out, f"bench-{name}-speed-accuracy.png"), written)


# A bar whose AUC rounds to 0 at 3 decimals is drawn as nothing at all and reads as missing
# data: it gets a marker on the axis and a "0"; a result that is missing gets "n/a".
ZERO_AUC = 0.0005


def mark_empty_bars(ax, xs, ys, colour):
    for x, y in zip(xs, ys):
        if math.isnan(y):
            ax.text(x, 0.02, "n/a", ha="center", va="bottom", fontsize=6, rotation=90,
                    color="0.4", gid="no-result")
        elif y < ZERO_AUC:
            ax.plot([x], [0.0], marker="v", markersize=5, color=colour, clip_on=False,
                    gid="zero-auc")
            ax.text(x, 0.03, "0", ha="center", va="bottom", fontsize=7, color=colour,
                    gid="zero-auc-label")


def sequence_bars(d, name, s, out, written):
    save(sequence_bars_figure(d, name, s), os.path.join(out, f"bench-{name}-sequences.png"),
         written)


def sequence_bars_figure(d, name, s):
    paths = [p for p in d["paths"] if p in s["summary"]]
    seqs = [q["name"] for q in s["sequences"]]
    col = colours(d["trackers"])
    fig, axes = plt.subplots(len(paths), 1, figsize=(max(8, 0.9 * len(seqs) + 3),
                                                      2.3 * len(paths) + 1.2),
                             sharex=True, squeeze=False)
    n = len(d["trackers"])
    width = 0.8 / n
    for ax, p in zip(axes[:, 0], paths):
        for i, t in enumerate(d["trackers"]):
            ys = [q["results"].get(p, {}).get(t, {}).get("auc", float("nan"))
                  for q in s["sequences"]]
            xs = [k + (i - (n - 1) / 2) * width for k in range(len(seqs))]
            ax.bar(xs, ys, width, color=col[t], label=t)
            mark_empty_bars(ax, xs, ys, col[t])
        ax.set_ylim(0, 1)
        ax.set_ylabel(f"AUC, {p}")
        ax.grid(alpha=0.3, axis="y")
    axes[0][0].legend(ncol=n, fontsize=8, loc="lower left", bbox_to_anchor=(0, 1.02))
    axes[-1][0].set_xticks(range(len(seqs)))
    axes[-1][0].set_xticklabels(seqs, rotation=35, ha="right", fontsize=8)
    fig.suptitle(f"{name}: success AUC per sequence and path", y=1.0)
    fig.tight_layout()
    return fig


def speed_plots(d, out, written):
    sp = d.get("speed")
    if not sp:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    scenes = []
    for t in sp["targets"]:
        if t["scene"] not in scenes:
            scenes.append(t["scene"])
    for k, scene in enumerate(scenes):
        pts = [t for t in sp["targets"] if t["scene"] == scene]
        xs = [t["targets"] for t in pts]
        c = plt.get_cmap("tab10")(k)
        ax.plot(xs, [t["ms"]["median"] for t in pts], "o-", color=c, label=f"{scene}, median")
        ax.plot(xs, [t["ms"]["p99"] for t in pts], "x--", color=c, alpha=0.7,
                label=f"{scene}, p99")
    ax.axhline(40, color="grey", ls=":", label="40 ms (25 fps)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    counts = sorted({t["targets"] for t in sp["targets"]})
    ax.set_xticks(counts)
    ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_xlabel("targets")
    ax.set_ylabel("element time per frame (ms)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set_title("colorhisttrack: time per frame against the number of targets")
    save(fig, os.path.join(out, "bench-speed-targets.png"), written)

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ms = [r["m"] for r in sp["radius"]]
    ax.plot(ms, [r["ms"]["median"] for r in sp["radius"]], "o-", label="colorhisttrack, median")
    ax.plot(ms, [r["ms"]["p99"] for r in sp["radius"]], "x--", label="colorhisttrack, p99")
    one = sp.get("one_target_720x576", {}).get("peers", {})
    for k, (peer, r) in enumerate(one.items()):
        ax.axhline(r["ms"]["median"], color=plt.get_cmap("tab10")(k + 2), ls=":",
                   label=f"cvtracker {peer}, median")
    ax.set_yscale("log")
    ax.set_xlabel("search radius m (pixels)")
    ax.set_ylabel("element time per frame (ms)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set_title("one 70x110 target at 720x576: time against the search radius")
    save(fig, os.path.join(out, "bench-speed-radius.png"), written)


LONG_TERM_SCENES = ("gen-leave", "gen-hide")


def goals(d):
    """The goals of issues 10 and 11 checked against this run (ours = the tracker "cht")."""
    ours = "cht" if "cht" in d["trackers"] else next((t for t in d["trackers"] if is_ours(d, t)),
                                                     None)
    rows = []

    def row(goal, value, met):
        rows.append(f"| {goal} | {value} | {'yes' if met else '**no**'} |")

    for name, s in d["sets"].items():
        rgb = s["summary"].get("rgb", {})
        o = rgb.get(ours)
        if not o:
            continue
        if "CSRT" in rgb:
            c = rgb["CSRT"]
            row(f"{name}, rgb: mean AUC of {ours} ≥ CSRT's", f"{f3(o['auc'])} vs {f3(c['auc'])}",
                o["auc"] >= c["auc"])
            ratio = o["ms"]["median"] / c["ms"]["median"]
            row(f"{name}, rgb: median time ≤ 1/5 of CSRT's", f"{ratio:.3f} of CSRT's", ratio <= 0.2)
        sp = s["summary"].get("spread", {}).get(ours)
        if sp is not None:
            row(f"{name}: mean spread across rgb/i420/nv12/h264 ≤ 0.05", f3(sp), sp <= 0.05)
        # Spikes within a sequence: its own p99 over its own median (pooling the frames of all
        # sequences mixes small and large targets, whose times differ by design).
        per = [q["results"]["rgb"][ours]["ms"]["p99_over_median"] for q in s["sequences"]
               if ours in q.get("results", {}).get("rgb", {})
               and q["results"]["rgb"][ours].get("ms", {}).get("p99_over_median")]
        if per:
            worst = max(per)
            row(f"{name}, rgb: p99 ≤ 2 × median element time within each sequence (worst)",
                f"{worst:.2f} ×", worst <= 2)
        if o["ms"]["median"] > 0:
            q = o["ms"]["p99"] / o["ms"]["median"]
            row(f"{name}, rgb: the same over all frames of all sequences pooled", f"{q:.1f} ×",
                q <= 2)
        if name != "otb":
            row(f"{name}, rgb: mean AUC ≥ 0.85", f3(o["auc"]), o["auc"] >= 0.85)
            # Issue 10's goal was set on the six paper-like scenes; the long-term scenes
            # (gen-leave, gen-hide) came later and are issue 19's.
            six = [q["results"]["rgb"][ours]["auc"] for q in s["sequences"]
                   if q["name"] not in LONG_TERM_SCENES
                   and ours in q.get("results", {}).get("rgb", {})]
            if six and len(six) < len(s["sequences"]):
                m = sum(six) / len(six)
                row(f"{name}, rgb: mean AUC ≥ 0.85 over the {len(six)} scenes of issue 10 "
                    "(without gen-leave, gen-hide)", f3(m), m >= 0.85)
        if o.get("hidden_frames"):
            share = o["boxes_while_hidden"] / o["hidden_frames"]
            row(f"{name}, rgb: ≤ 10 % of invisible-target frames with a box",
                f"{o['boxes_while_hidden']}/{o['hidden_frames']} = {100 * share:.0f} %",
                share <= 0.1)
    sp = d.get("speed")
    if sp:
        mosse = sp["one_target_720x576"]["peers"].get("MOSSE")
        if mosse:
            r = mosse["ours_over_peer"]
            row("one target, 720×576, m = 50: time ≤ MOSSE's", f"{r:.2f} × MOSSE's", r <= 1)
        for t in sp["targets"]:
            if t["targets"] == 100:
                row(f"100 targets, {t['scene']}: ≥ 25 fps", f"{t['fps']:.1f} fps", t["fps"] >= 25)
        worst = max((t["ms"]["p99_over_median"] for t in sp["targets"]), default=None)
        if worst is not None:
            row("speed runs: p99 ≤ 2 × median (worst point)", f"{worst:.2f} ×", worst <= 2)
    if not rows:
        return []
    return ["#### Goals of issues 10 and 11 in this run", "",
            "| goal | this run | met |", "|---|---|---|"] + rows + [""]


def path_table(d, s, paths, cell):
    """A table of one row per tracker and one column per path; cell(summary or None)."""
    lines = ["| tracker | " + " | ".join(paths) + " |", "|---" * (len(paths) + 1) + "|"]
    for t in d["trackers"]:
        row = [f"**{t}**" if is_ours(d, t) else t]
        row += [cell(s["summary"][p].get(t)) for p in paths]
        lines.append("| " + " | ".join(row) + " |")
    return lines + [""]


def tables(d):
    """Markdown tables; every figure uses the same rounding as the legends."""
    lines = []
    lines.append(f"One run of `{d['command']}` on {d['date']}, {d['machine_threads']} hardware "
                 f"threads, {d.get('run_seconds', 0) / 60:.1f} min in all.")
    lines.append("")
    lines += goals(d)
    for name, s in d["sets"].items():
        paths = [p for p in d["paths"] if p in s["summary"]]
        lines.append(f"#### {name}: mean success AUC ({len(s['sequences'])} sequences)")
        lines.append("")
        head = "| tracker | " + " | ".join(paths) + " | spread (mean of max − min over "
        head += ", ".join(p for p in GST_PATHS if p in paths) + ") |"
        lines.append(head)
        lines.append("|---" * (len(paths) + 2) + "|")
        for t in d["trackers"]:
            row = [f"**{t}**" if is_ours(d, t) else t]
            for p in paths:
                r = s["summary"][p].get(t)
                row.append(f3(r["auc"]) if r else "-")
            row.append(f3(s["summary"].get("spread", {}).get(t)))
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
        lines.append(f"#### {name}: precision at 20 px, and element time per frame "
                     "(median / p99 ms, all frames of all sequences)")
        lines.append("")
        lines += path_table(d, s, paths, lambda r: (
            f"{f3(r['precision20'])} · {fms(r['ms']['median'])} / {fms(r['ms']['p99'])}"
            if r else "-"))
        if any("hidden_frames" in s["summary"][p].get(t, {}) for p in paths for t in d["trackers"]):
            lines.append(f"#### {name}: frames without a box (of the scored frames), and boxes "
                         "shown while the target is invisible (of the invisible frames)")
            lines.append("")
            lines += path_table(d, s, paths, lambda r: (
                f"{r['frames_without_box']}/{r['scored_frames']} · "
                f"{r['boxes_while_hidden']}/{r['hidden_frames']}"
                if r and "hidden_frames" in r else "-"))
        if any("lt_f" in s["summary"][p].get(t, {}) for p in paths for t in d["trackers"]):
            lines.append(f"#### {name}: long-term precision · recall · F, and shown boxes that "
                         "overlap nothing of the target (of all shown boxes)")
            lines.append("")
            lines += path_table(d, s, paths, lambda r: (
                f"{f3(r['lt_precision'])} · {f3(r['lt_recall'])} · {f3(r['lt_f'])} · "
                f"{100 * r['wrong_share']:.1f} %"
                if r and "lt_f" in r else "-"))
        ratios = s["summary"].get("time_ratio", {})
        if ratios:
            lines.append(f"#### {name}: median time ratios, same run")
            lines.append("")
            keys = sorted({k for p in ratios.values() for k in p})
            lines.append("| path | " + " | ".join(keys) + " |")
            lines.append("|---" * (len(keys) + 1) + "|")
            for p in paths:
                if p in ratios:
                    lines.append(f"| {p} | " + " | ".join(f3(ratios[p].get(k)) for k in keys)
                                 + " |")
            lines.append("")
        lines.append(f"#### {name}: success AUC per sequence "
                     "(path by path; spread = max − min over the GStreamer paths)")
        lines.append("")
        for t in d["trackers"]:
            lines.append(f"<details><summary>{t}</summary>")
            lines.append("")
            lines.append("| sequence | frames | " + " | ".join(paths) + " | spread |")
            lines.append("|---" * (len(paths) + 3) + "|")
            for q in s["sequences"]:
                row = [q["name"], str(q["frames"])]
                for p in paths:
                    r = q["results"].get(p, {}).get(t)
                    row.append(f3(r["auc"]) if r else "-")
                row.append(f3(q["spread"].get(t)))
                lines.append("| " + " | ".join(row) + " |")
            lines.append("")
            lines.append("</details>")
            lines.append("")
    for setname, seqs in d.get("mot", {}).items():
        lines.append(f"#### mot ({setname}): identity in a crowd, each person started at their "
                     "first box")
        lines.append("")
        lines.append("| sequence | tracker | people | frames | IDF1 | boxes on another person "
                     "| switches | fps (median) |")
        lines.append("|---|---|---|---|---|---|---|---|")
        for r in seqs:
            lines.append(f"| {r['sequence']} | {r['tracker']} | {r['people']} | {r['frames']} | "
                         f"{f3(r['idf1'])} | {100 * r['on_other_share']:.1f} % | "
                         f"{r['switches']} | {1000 / max(r['ms']['median'], 1e-9):.0f} |")
        lines.append("")
    sp = d.get("speed")
    if sp:
        lines.append("#### Speed through the element: time per frame against targets")
        lines.append("")
        lines.append("| scene | targets | median ms | p99 ms | p99 / median | fps |")
        lines.append("|---|---|---|---|---|---|")
        for t in sp["targets"]:
            lines.append(f"| {t['scene']} | {t['targets']} | {fms(t['ms']['median'])} | "
                         f"{fms(t['ms']['p99'])} | {t['ms']['p99_over_median']:.2f} | "
                         f"{t['fps']:.0f} |")
        lines.append("")
        lines.append("#### One 70×110 target at 720×576: search radius, and cvtracker on the "
                     "same frames")
        lines.append("")
        lines.append("| tracker | median ms | p99 ms | colorhisttrack m = 50 / this |")
        lines.append("|---|---|---|---|")
        for r in sp["radius"]:
            lines.append(f"| colorhisttrack m = {r['m']} | {fms(r['ms']['median'])} | "
                         f"{fms(r['ms']['p99'])} | |")
        for peer, r in sp["one_target_720x576"]["peers"].items():
            lines.append(f"| cvtracker {peer} | {fms(r['ms']['median'])} | "
                         f"{fms(r['ms']['p99'])} | {f3(r['ours_over_peer'])} |")
        lines.append("")
    return "\n".join(lines) + "\n"


def splice_docs(doc, fragment, images):
    text = open(doc).read()
    begin, end = "<!-- bench:begin -->", "<!-- bench:end -->"
    if begin not in text or end not in text:
        sys.exit(f"plots.py: {doc} has no {begin} ... {end} markers")
    pics = "\n".join(f"![{os.path.splitext(os.path.basename(p))[0]}](images/{os.path.basename(p)})"
                     for p in images)
    body = f"{begin}\n<!-- generated by bench/plots.py --docs from results.json -->\n\n"
    body += fragment + "\n" + pics + "\n" + end
    text = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: body, text, flags=re.S)
    open(doc, "w").write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("results", help="chtbench's results.json")
    ap.add_argument("--docs", action="store_true",
                    help="copy plots to docs/images and the tables into docs/benchmarks.md")
    a = ap.parse_args()
    try:
        d = json.load(open(a.results))
    except (OSError, ValueError) as e:
        sys.exit(f"plots.py: cannot read {a.results}: {e}")
    out = os.path.dirname(os.path.abspath(a.results))
    written = []
    for name, s in d["sets"].items():
        curves(d, name, s, out, written, "success", "overlap threshold",
               [i / 20 for i in range(21)], "success plots (legend: AUC)",
               lambda t, r: f"{t} [{f3(r['auc'])}]")
        curves(d, name, s, out, written, "precision", "location error threshold (px)",
               list(range(51)), "precision plots (legend: at 20 px)",
               lambda t, r: f"{t} [{f3(r['precision20'])}]")
        speed_accuracy(d, name, s, out, written)
        sequence_bars(d, name, s, out, written)
    speed_plots(d, out, written)
    md = tables(d)
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write(md)
    print(f"plots.py: {len(written)} plots and tables.md in {out}")
    if a.docs:
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        images = []
        for p in written:
            dst = os.path.join(root, "docs", "images", os.path.basename(p))
            shutil.copyfile(p, dst)
            images.append(dst)
        splice_docs(os.path.join(root, "docs", "benchmarks.md"), md, images)
        print(f"plots.py: docs/benchmarks.md and {len(images)} docs/images/bench-*.png updated")


if __name__ == "__main__":
    main()
