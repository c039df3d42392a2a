#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# The build without OpenCV (-Dopencv=disabled), with OpenCV installed or not: nothing compiles
# or links against it, the plugin module has the four elements colorhisttrack, tileservo,
# chtmetapublish and mavlinkcamera, weightoverlay's module, the sequence generator, the
# benchmark and the tests that need them are left out, and every test that remains passes.
# Usage: scripts/no-opencv.sh [BUILD_DIR]   (default build-noopencv; CI runs it)
set -euo pipefail
cd "$(dirname "$0")/.."
builddir=${1:-build-noopencv}
opts=(--werror -Dtests=enabled -Dgst=enabled -Dintrospection=enabled -Dopencv=disabled)
t=$SECONDS
if [ -d "$builddir" ]; then
  meson setup --reconfigure "$builddir" "${opts[@]}" > /dev/null
else
  meson setup "$builddir" "${opts[@]}" > /dev/null
fi
grep -E '^ +(OpenCV|Benchmark)' "$builddir/meson-logs/meson-log.txt" | tail -2 || true
if grep -E -- '-lopencv|/opencv4' "$builddir/build.ninja"; then
  echo "no-opencv: a target compiles or links against OpenCV" >&2
  exit 1
fi
meson compile -C "$builddir"
echo "no-opencv: configured and built in $((SECONDS - t)) s"
[ ! -e "$builddir/gst/libgstchtoverlay.so" ] || {
  echo "no-opencv: the overlay module was built" >&2
  exit 1
}
if ldd "$builddir/gst/libgstcolorhisttrack.so" | grep libopencv; then
  echo "no-opencv: the plugin module loads OpenCV" >&2
  exit 1
fi
# The plugin as gst-inspect-1.0 sees it: the four elements and no weightoverlay.
export GST_PLUGIN_PATH_1_0=$PWD/$builddir/gst GST_REGISTRY_1_0=$PWD/$builddir/registry-no-opencv.bin
features=$(gst-inspect-1.0 "$builddir/gst/libgstcolorhisttrack.so" | sed -n 's/^  \([a-z]*\): .*/\1/p' |
  sort | tr '\n' ' ')
[ "$features" = "chtmetapublish colorhisttrack mavlinkcamera tileservo " ] || {
  echo "no-opencv: the plugin has \"$features\", expected its four elements" >&2
  exit 1
}
if gst-inspect-1.0 weightoverlay > /dev/null 2>&1; then
  echo "no-opencv: weightoverlay is there" >&2
  exit 1
fi
echo "no-opencv: gst-inspect-1.0 colorhisttrack: $features; no weightoverlay; ldd shows no OpenCV"
unset GST_PLUGIN_PATH_1_0 GST_REGISTRY_1_0
t=$SECONDS
rc=0
meson test -C "$builddir" --print-errorlogs --num-processes 2 || rc=$?
echo "no-opencv: $(/usr/bin/python3 scripts/testlog-counts.py "$builddir/meson-logs/testlog.json") in $((SECONDS - t)) s"
exit "$rc"
