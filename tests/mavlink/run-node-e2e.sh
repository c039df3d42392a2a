#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Installs node-mavlink into the build tree (once), checks chtmavlink's message layouts against
# its mavlink-mappings, runs the end-to-end test with it, then
# the cookbook's ground station (examples/mavlink-gcs.cjs) against the cookbook's camera line.
# Skips (exit 77) only when the npm registry cannot be reached.
# Usage: run-node-e2e.sh SOURCE_ROOT BUILD_ROOT
set -euo pipefail
src=$1 build=$2
dir="$build/tests/mavlink/npm"
pkg="node-mavlink@2.3.0"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "node or npm missing: scripts/install-deps.sh installs nodejs and npm" >&2
  exit 1
fi
if [ ! -f "$dir/node_modules/node-mavlink/package.json" ]; then
  mkdir -p "$dir"
  # Bounded, so that an unreachable registry is a skip within the test's time, not a timeout.
  if ! timeout 180 npm install --prefix "$dir" --no-audit --no-fund --loglevel=error \
      --fetch-retries=1 --fetch-retry-maxtimeout=20000 --fetch-timeout=60000 \
      "$pkg" >"$dir/install.log" 2>&1; then
    if ! timeout 20 npm ping >/dev/null 2>&1; then
      echo "SKIP: the npm registry cannot be reached, so $pkg cannot be installed" \
        "(see $dir/install.log)"
      exit 77
    fi
    cat "$dir/install.log" >&2
    echo "npm install $pkg failed although the registry answers" >&2
    exit 1
  fi
fi
export GST_PLUGIN_PATH="$build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
export NODE_PATH="$dir/node_modules"
node "$src/tests/mavlink/check-layouts.cjs" "$build/tests/mavlink/mavlink-layouts"
node "$src/tests/mavlink/e2e.cjs" "$build"

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
gst-launch-1.0 -q videotestsrc pattern=ball is-live=true num-buffers=150 \
  ! video/x-raw,width=320,height=240 ! colorhisttrack \
  ! mavlinkcamera bind-port=0 remote-host=127.0.0.1 remote-port="$port" ! fakesink &
camera=$!
out=$(timeout 30 node "$src/examples/mavlink-gcs.cjs" --listen "$port" \
  --track 0.4,0.35,0.6,0.65 --stop-after 3 --seconds 4.5)
wait "$camera"
for want in "camera information: 320x240, tracking point, tracking rectangle" \
    "ack CAMERA_TRACK_RECTANGLE: ACCEPTED" "status ACTIVE box 0.4" \
    "ack CAMERA_STOP_TRACKING: ACCEPTED"; do
  if ! grep -qF "$want" <<<"$out"; then
    echo "examples/mavlink-gcs.cjs did not print \"$want\":" >&2
    echo "$out" >&2
    exit 1
  fi
done
if ! tail -n 1 <<<"$out" | grep -q "status IDLE"; then
  echo "the status is not IDLE after STOP: $(tail -n 1 <<<"$out")" >&2
  exit 1
fi
echo "examples/mavlink-gcs.cjs: $(grep -c 'status ACTIVE' <<<"$out") ACTIVE statuses, IDLE after STOP"
