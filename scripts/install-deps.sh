#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Installs the Debian 12 packages colorhisttrack needs to build, test, benchmark and run its demo.
set -euo pipefail

packages=(
  build-essential meson ninja-build pkgconf clang-format
  libgtest-dev googletest
  libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev
  gstreamer1.0-tools gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-opencv
  libgstrtspserver-1.0-dev gstreamer1.0-rtsp
  libopencv-dev
  gstreamer1.0-plugins-ugly gstreamer1.0-libav python3-matplotlib
  python3-gi python3-gst-1.0 gir1.2-gstreamer-1.0 gir1.2-gst-plugins-base-1.0 gir1.2-gst-rtsp-server-1.0
  gobject-introspection libgirepository1.0-dev python3-jsonschema
  debhelper fakeroot dpkg-dev lintian
  nodejs
  # The proof tools (scripts/fuzz.sh, valgrind.sh, soak.sh; docs/testing.md): clang with
  # libFuzzer and the sanitizer runtimes, valgrind with GLib's suppressions, plots of the soak.
  clang libclang-rt-dev valgrind libglib2.0-dev
)
# npm (the MAVLink test installs node-mavlink with it) comes with some nodejs builds
# (NodeSource) and is a package of its own in Debian.
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
