#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# chtbench's scoring end to end on a tiny generated sequence whose scores are known by hand:
# a red 16x16 square moving over flat grey (lossless PNG), which any tracker holds exactly.
#   truth .1: the exact boxes, frame 5 invisible (NaN): 6 scored frames at IoU 1, so
#             success is 1 below the threshold 1 and 0 at 1: AUC = 20/21; precision 1.
#   truth .2: frame 1 exact (the start box), then 8 px to the right of the square: IoU 1/3,
#             success for thresholds 0 .. 0.30 (7 of 21): AUC = 1/3; centre error 8 px, so
#             precision at 20 px = 1 and the precision curve is 0 below 8 px.
# Usage: check-bench-scoring.sh CHTBENCH OUTDIR
set -eu
bench=$1
out=$2
rm -rf "$out"
mkdir -p "$out/tiny/img"
/usr/bin/python3 - "$out/tiny" "$(dirname "$0")" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
from tinypng import write_png
root = sys.argv[1]
W, H, S = 96, 72, 16
def png(path, pixels):
    write_png(path, W, H, pixels)
t1, t2 = [], []
for n in range(8):
    x, y = 10 + 4 * n, 8 + 3 * n
    rows = []
    for j in range(H):
        row = []
        for i in range(W):
            row += [220, 30, 30] if x <= i < x + S and y <= j < y + S else [128, 128, 128]
        rows.append(row)
    png(f"{root}/img/{n + 1:06d}.png", rows)
    t1.append("NaN,NaN,NaN,NaN" if n == 4 else f"{x + 1},{y + 1},{S},{S}")
    t2.append(f"{x + 1 + (8 if n else 0)},{y + 1},{S},{S}")
open(f"{root}/groundtruth_rect.1.txt", "w").write("\n".join(t1) + "\n")
open(f"{root}/groundtruth_rect.2.txt", "w").write("\n".join(t2) + "\n")
PY
"$bench" --otb "$out/tiny" --paths imread,rgb --trackers cht --no-plots --out "$out" \
  > "$out/log.txt" 2>&1 || { cat "$out/log.txt"; exit 1; }
/usr/bin/python3 - "$out/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
seqs = {q["name"]: q for q in d["sets"]["otb-tiny"]["sequences"]}
assert set(seqs) == {"tiny.1", "tiny.2"}, seqs.keys()
for p in ["imread", "rgb"]:
    a = seqs["tiny.1"]["results"][p]["cht"]
    assert a["scored_frames"] == 6 and abs(a["auc"] - 20 / 21) < 1e-5, (p, a)
    assert a["precision20"] == 1 and a["frames_without_box"] == 0, (p, a)
    # Frame 5 is marked invisible but the square is there: the box shown counts as shown
    # while hidden (the figure that tells whether an occluded target is declared lost).
    assert a["hidden_frames"] == 1 and a["boxes_while_hidden"] == 1, (p, a)
    b = seqs["tiny.2"]["results"][p]["cht"]
    assert b["scored_frames"] == 7 and abs(b["auc"] - 1 / 3) < 1e-5, (p, b)
    assert b["success"] == [1] * 7 + [0] * 14, (p, b["success"])
    assert b["precision"] == [0] * 8 + [1] * 43 and b["precision20"] == 1, (p, b["precision"])
    m = d["sets"]["otb-tiny"]["summary"][p]["cht"]
    assert abs(m["auc"] - (20 / 21 + 1 / 3) / 2) < 1e-5, (p, m["auc"])
print("scoring matches the hand-computed AUC, success and precision curves")
PY
