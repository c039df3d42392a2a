#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# chtgen's scene mode as a user runs it: the OTB layout (img/000001.jpg..., groundtruth_rect
# with NaN on hidden frames, meta.json), the same bytes for the same seed, one ground-truth
# file per target for the multi-target scene, clear refusals of bad input, and a folder that
# chtbench reads as it is.
set -eu
chtgen=$1
work=$2
chtbench=${3:-}
rm -rf "$work"
mkdir -p "$work"
fail() { echo "check-scenes: $*" >&2; exit 1; }

# Layout and determinism: two runs of the same scene and seed give the same files.
"$chtgen" --scene Pennon --frames 4 --out "$work/a" > "$work/a.log"
"$chtgen" --scene pennon --frames 4 --out "$work/b" > "$work/b.log"
for t in red blue; do
  d="$work/a/Pennon_$t"
  [ -s "$d/img/000001.jpg" ] && [ -s "$d/img/000004.jpg" ] || fail "no frames in $d/img"
  [ ! -e "$d/img/000005.jpg" ] || fail "--frames 4 wrote a fifth frame"
  [ "$(grep -c . "$d/groundtruth_rect.txt")" = 4 ] || fail "$d: not 4 ground-truth lines"
  grep -Eq '^[0-9]+,[0-9]+,[0-9]+,[0-9]+$' "$d/groundtruth_rect.txt" || fail "$d: bad truth line"
  /usr/bin/python3 -c "import json,sys; m=json.load(open(sys.argv[1])); assert m['scene']=='Pennon' and m['frames']==4 and m['hidden_frames']==[], m" "$d/meta.json" \
    || fail "$d/meta.json"
done
(cd "$work/a" && find . -type f ! -name '*.log' -exec md5sum {} + | sort -k2) > "$work/a.sum"
(cd "$work/b" && find . -type f ! -name '*.log' -exec md5sum {} + | sort -k2) > "$work/b.sum"
cmp -s "$work/a.sum" "$work/b.sum" || { diff "$work/a.sum" "$work/b.sum" | head; fail "same seed, other bytes"; }
"$chtgen" --scene Pennon --frames 1 --seed 2 --out "$work/c" > /dev/null
cmp -s "$work/a/Pennon_red/img/000001.jpg" "$work/c/Pennon_red/img/000001.jpg" \
  && fail "seed 2 gives the same first frame as seed 1"

# Hidden frames are NaN lines and listed in meta.json (1-based).
"$chtgen" --scene Occlusion --frames 140 --out "$work/o" > /dev/null
gt="$work/o/Occlusion_walker/groundtruth_rect.txt"
[ "$(grep -c '^NaN,NaN,NaN,NaN$' "$gt")" = 6 ] || fail "$gt: expected 6 hidden frames in the first 140"
/usr/bin/python3 -c "
import json, sys
m = json.load(open(sys.argv[1]))
lines = open(sys.argv[2]).read().split()
assert m['hidden_frames'] == [i + 1 for i, l in enumerate(lines) if l.startswith('NaN')], m['hidden_frames']
assert m['absent_frames'] == 6
" "$work/o/Occlusion_walker/meta.json" "$gt" || fail "meta.json hidden_frames"

# The thermal scene is written as one-channel JPEGs.
"$chtgen" --scene Thermal --frames 1 --out "$work/t" > /dev/null
/usr/bin/python3 -c "
import sys
data = open(sys.argv[1], 'rb').read()
i = data.index(b'\xff\xc0')  # baseline frame header: length, precision, height, width, components
assert data[i + 9] == 1, data[i + 9]
" "$work/t/Thermal_runner/img/000001.jpg" || fail "thermal frames are not grey JPEGs"

# The multi-target scene: one folder, one ground-truth file per target.
"$chtgen" --scene DenseCrowd --frames 2 --out "$work/d" > /dev/null
for n in $(seq 1 20); do
  [ "$(grep -c . "$work/d/DenseCrowd/groundtruth_rect.$n.txt")" = 2 ] || fail "DenseCrowd target $n"
done
[ ! -e "$work/d/DenseCrowd/groundtruth_rect.21.txt" ] || fail "more than 20 DenseCrowd targets"
# ... and the same boxes as MOTChallenge gt.txt (frame,id,x,y,w,h,1,-1,-1,-1) for chtbench --mot:
# every target's line of each frame, equal to its groundtruth_rect.N.txt line.
gtm="$work/d/DenseCrowd/gt.txt"
[ "$(grep -c . "$gtm")" = 40 ] || fail "DenseCrowd gt.txt: not 20 targets x 2 frames"
for n in $(seq 1 20); do
  for f in 1 2; do
    want="$f,$n,$(sed -n "${f}p" "$work/d/DenseCrowd/groundtruth_rect.$n.txt"),1,-1,-1,-1"
    grep -qx "$want" "$gtm" || fail "DenseCrowd gt.txt lacks \"$want\""
  done
done

# Bad input: a clear message, exit status 2 (usage) or 1 (cannot write), nothing half-done.
expect() {
  local want=$1 pattern=$2; shift 2
  set +e
  "$chtgen" "$@" > "$work/err.out" 2> "$work/err.log"
  local rc=$?
  set -e
  [ "$rc" = "$want" ] || fail "chtgen $*: exit $rc, expected $want"
  grep -q "$pattern" "$work/err.log" || { cat "$work/err.log"; fail "chtgen $*: no \"$pattern\""; }
}
expect 2 'unknown scene "Nope"; known: Crowd' --scene Nope --out "$work/x"
[ ! -e "$work/x" ] || fail "an unknown scene created its folder"
expect 2 "needs --out DIR or --still" --scene Crowd
expect 2 "has 180 frames, no frame 181" --scene Pennon --still 181 "$work/s.jpg"
"$chtgen" --scene Pennon --still 3 "$work/s.jpg"
[ -s "$work/s.jpg" ] || fail "--still alone wrote nothing"
expect 2 "either --scene or --scenes-all" --scene Crowd --out "$work/x" --scenes-all "$work/y"
expect 2 "bad argument" --scene Crowd --out "$work/x" --frames -3
expect 2 "go with --scene" --otb "$work/x" --still 1 "$work/s.jpg"
touch "$work/file"
expect 1 "cannot create" --scene Pennon --frames 1 --out "$work/file"
"$chtgen" --list-scenes | grep -qx "Occlusion: walker car" || fail "--list-scenes"

# chtbench reads the folder as it is (the imread path), NaN frames included.
if [ -n "$chtbench" ]; then
  "$chtbench" --otb "$work/o" --paths imread --trackers cht --no-plots --out "$work/bench" > "$work/bench.log" 2>&1 \
    || { cat "$work/bench.log"; fail "chtbench cannot read the scene folders"; }
  grep -q "Occlusion_walker" "$work/bench.log" || { cat "$work/bench.log"; fail "no Occlusion_walker in chtbench's table"; }
fi
echo "scene folders ok"
