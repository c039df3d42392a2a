#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Smoke run of chtbench: every tracker on the generated sequences and the quick speed mode;
# checks that the table, the JSON and the plots come out. Asserts no timing.
set -eu
bench=$1
out=$2
rm -rf "$out"
"$bench" --generated --speed --quick --out "$out" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
for f in results.json generated-success.png generated-precision.png generated-speed-accuracy.png; do
  [ -s "$out/$f" ] || { echo "missing $out/$f"; cat "$out.log"; exit 1; }
done
for t in cht-exhaustive cht-particle cht-adapt KCF CSRT MOSSE MedianFlow MIL CamShift; do
  grep -q "\"$t\"" "$out/results.json" || { echo "no $t in results.json"; exit 1; }
done
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['generated']['trackers']['cht-exhaustive']['auc'] > 0.5, d" "$out/results.json"
grep -q "MEAN AUC" "$out.log"
echo "benchmark smoke run ok: $(grep -c . "$out.log") lines of report"
