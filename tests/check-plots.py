#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# bench/plots.py on a tiny hand-made result: a sequence where a tracker scored an AUC of 0 gets
# a visible marker and a "0" (a bar of height 0 is drawn as nothing and read as missing data),
# and a missing result says "n/a". Usage: check-plots.py SOURCE_ROOT
import importlib.util
import os
import sys

spec = importlib.util.spec_from_file_location(
    "plots", os.path.join(sys.argv[1], "bench", "plots.py"))
plots = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plots)

d = {"paths": ["rgb"], "trackers": ["colorhisttrack", "KCF"]}
s = {"summary": {"rgb": {}},
     "sequences": [{"name": "plain", "results": {"rgb": {"colorhisttrack": {"auc": 0.8},
                                                         "KCF": {"auc": 0.0}}}},
                   {"name": "occluded", "results": {"rgb": {"colorhisttrack": {"auc": 0.0}}}}]}
fig = plots.sequence_bars_figure(d, "tiny", s)
gids = [a.get_gid() for ax in fig.axes for a in ax.get_children()]
problems = []
if gids.count("zero-auc") != 2 or gids.count("zero-auc-label") != 2:
    problems.append(f"expected 2 zero-AUC markers and labels, got {gids.count('zero-auc')} and "
                    f"{gids.count('zero-auc-label')}")
if gids.count("no-result") != 1:
    problems.append(f"expected 1 n/a for the missing result, got {gids.count('no-result')}")
for p in problems:
    print("FAIL", p)
print("per-sequence bars: zero AUC and missing results are visible" if not problems else "")
sys.exit(1 if problems else 0)
