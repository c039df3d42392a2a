#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# chtbench --mot end to end on a tiny MOTChallenge folder whose scores are known by hand: a red
# and a blue 16x16 square moving apart over flat grey (lossless PNG). Person 1 (red) is in all
# 8 frames, person 2 (blue) from frame 3 on, so person 2's track must start with add-target on
# frame 3. Each track holds its square exactly: TP = 7 + 5 (start frames are not scored),
# no FP or FN, IDF1 = 1, nothing on another person, no switch; 8 + 6 boxes in the result file.
# Usage: check-bench-mot.sh CHTBENCH OUTDIR
set -eu
bench=$1
out=$2
rm -rf "$out"
mkdir -p "$out/TINY-01/img1" "$out/TINY-01/gt"
/usr/bin/python3 - "$out/TINY-01" "$(dirname "$0")" <<'PY'
import sys
sys.path.insert(0, sys.argv[2])
from tinypng import write_png
root = sys.argv[1]
W, H, S = 160, 96, 16
def png(path, pixels):
    write_png(path, W, H, pixels)
gt = []
for n in range(8):
    red = (20 + 3 * n, 20)
    blue = (110 - 3 * n, 60)
    rows = []
    for j in range(H):
        row = []
        for i in range(W):
            if red[0] <= i < red[0] + S and red[1] <= j < red[1] + S:
                row += [220, 30, 30]
            elif n >= 2 and blue[0] <= i < blue[0] + S and blue[1] <= j < blue[1] + S:
                row += [30, 40, 220]
            else:
                row += [128, 128, 128]
        rows.append(row)
    png(f"{root}/img1/{n + 1:06d}.png", rows)
    gt.append(f"{n + 1},1,{red[0] + 1},{red[1] + 1},{S},{S},1,-1,-1,-1")
    if n >= 2:
        gt.append(f"{n + 1},2,{blue[0] + 1},{blue[1] + 1},{S},{S},1,-1,-1,-1")
open(f"{root}/gt/gt.txt", "w").write("\n".join(gt) + "\n")
PY
"$bench" --mot "$out" --trackers cht --no-plots --out "$out/result" \
  > "$out/log.txt" 2>&1 || { cat "$out/log.txt"; exit 1; }
/usr/bin/python3 - "$out/result" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/results.json"))
(r,) = d["mot"][next(iter(d["mot"]))]
assert r["sequence"] == "TINY-01" and r["people"] == 2 and r["frames"] == 8, r
assert (r["tp"], r["fp"], r["fn"]) == (12, 0, 0), r
assert r["idf1"] == 1 and r["on_other_share"] == 0 and r["switches"] == 0, r
starts = {p["person"]: p["start"] for p in r["per_person"]}
assert starts == {1: 0, 2: 2}, starts
lines = open(sys.argv[1] + "/TINY-01.cht.txt").read().split()
assert len(lines) == 14, lines
assert "3,2,105,61,16.0,16.0,1,-1,-1,-1" in lines or "3,2,105,61,16,16,1,-1,-1,-1" in lines, lines[:6]
print("bench-mot: IDF1 1, 12 true positives, person 2 started on frame 3")
PY
