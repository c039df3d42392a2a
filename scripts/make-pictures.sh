#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Makes the pictures in docs/images from real runs: the demo's still (boxes, ids, the
# fingerprint view inside the boxes, the tile grid) and the whole-frame weight view.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/pictures
./scripts/demo.sh "$out" >/dev/null
mkdir -p docs/images
export GST_PLUGIN_PATH="$PWD/build/gst"
gst-launch-1.0 -q filesrc location="$out/tracked-frame.jpg" ! jpegdec ! videoconvert ! videoscale \
  ! video/x-raw,width=480,height=360 ! jpegenc quality=80 ! filesink location=docs/images/demo.jpg
# Frame 90 of the same clip with the first target's weights over the whole frame: which
# background colours compete with it.
roi=$(build/examples/chtgen --width 640 --height 480 --frames 1 --targets 3 --seed 8 \
        --raw "$out/one.rgb" --print-roi --roi-margin 6)
gst-launch-1.0 -q filesrc location="$out/input.avi" ! decodebin \
  ! colorhisttrack roi="$roi" ! weightoverlay weight-region=frame weight-scale=log grid-target=1 \
  ! videoconvert ! jpegenc quality=80 ! multifilesink location="$out/frame-%03d.jpg"
gst-launch-1.0 -q filesrc location="$out/frame-090.jpg" ! jpegdec ! videoconvert ! videoscale \
  ! video/x-raw,width=480,height=360 ! jpegenc quality=80 ! filesink location=docs/images/weights-frame.jpg
rm -f "$out"/frame-*.jpg "$out/one.rgb" "$out/one.rgb.gt"
ls -l docs/images
