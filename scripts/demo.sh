#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# The main job on an embedded default: installs what is needed, builds, generates a clip of
# three coloured targets moving over a textured background, encodes it to an AVI file, and runs
# it through the real pipeline (filesrc ! decodebin ! colorhisttrack ! weightoverlay ! encoder)
# into an annotated WebM video. Usage: scripts/demo.sh [output-dir]
# BUILD_DIR selects the build folder (default build, which scripts/test.sh uses too: it then
# builds only what the demo did not).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}
say() { echo "demo: $*"; }
say "checking the Debian packages (scripts/install-deps.sh)"
./scripts/install-deps.sh
build=$(realpath -m "${BUILD_DIR:-build}")
if [ ! -f "$build/build.ninja" ]; then
  # The options of scripts/test.sh, so that it reuses this folder and what is built here.
  say "configuring $build"
  meson setup "$build" --werror -Dtests=enabled -Dgst=enabled -Dintrospection=enabled
fi
# Only the two plugin modules and the clip generator: the tests, the benchmark and the soak
# tool are scripts/test.sh's to build. ninja shows its progress, one line per step.
say "building the plugins and the clip generator in $build (the first time takes a few minutes)"
meson compile -C "$build" gstcolorhisttrack gstchtoverlay chtgen
mkdir -p "$out"
width=640 height=480 frames=150
# Seed 8: three targets whose paths never cross (crossing targets are discussed in
# docs/algorithm.md under limitations). The start boxes are 6 px too large on each side, as
# a user's drag would be, so the weight view shows background pixels dark inside them.
say "generating a ${width}x${height} clip of $frames frames with three targets"
roi=$("$build"/examples/chtgen --width $width --height $height --frames $frames --targets 3 \
        --seed 8 --raw "$out/clip.rgb" --print-roi --roi-margin 6)
export GST_PLUGIN_PATH="$build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"

say "encoding it to $out/input.avi (MJPEG, 4:2:0 as a camera sends it)"
gst-launch-1.0 -q filesrc location="$out/clip.rgb" \
  ! rawvideoparse width=$width height=$height format=rgb framerate=25/1 \
  ! videoconvert ! video/x-raw,format=I420 ! jpegenc quality=90 ! avimux \
  ! filesink location="$out/input.avi"
rm -f "$out/clip.rgb"
# chtgen wrote the targets' true boxes next to the raw clip; keep them under a plain name.
mv "$out/clip.rgb.gt" "$out/ground-truth.txt"

say "tracking it: filesrc ! decodebin ! colorhisttrack ! weightoverlay ! vp8enc ! webmmux"
gst-launch-1.0 -q filesrc location="$out/input.avi" ! decodebin \
  ! colorhisttrack roi="$roi" ! weightoverlay draw-grid=true ! tee name=t \
  t. ! queue ! videoconvert ! vp8enc deadline=1 target-bitrate=2000000 ! webmmux \
     ! filesink location="$out/tracked.webm" \
  t. ! queue ! videoconvert ! jpegenc quality=85 ! multifilesink location="$out/frame-%03d.jpg"
# Keep one still (frame 90) as a picture of the result.
mv "$out/frame-090.jpg" "$out/tracked-frame.jpg"
rm -f "$out"/frame-*.jpg

echo "input clip:      $out/input.avi ($frames frames, ${width}x${height}, targets start at $roi)"
echo "annotated video: $out/tracked.webm"
echo "one frame of it: $out/tracked-frame.jpg"
echo "ground truth:    $out/ground-truth.txt (per line: frame target-id x y width height)"
