#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# arm64 (the drone's companion computer: Raspberry Pi, Jetson, ModalAI) from a Debian 12 amd64
# machine: installs Debian's multiarch cross toolchain and the :arm64 libraries, cross-builds with
# cross/arm64-debian.ini, runs the tests under qemu-user (meson's exe_wrapper), builds the arm64
# .debs (dpkg-buildpackage -a arm64), lints them with lintian --pedantic and loads the packaged
# plugin under qemu. Prints the time of each step and the test counts.
# Usage: scripts/arm64.sh [--short] [BUILD_DIR] [OUT_DIR]   (defaults build-arm64, out/arm64)
#   --short (CI): the core (but its two slowest), element (GstHarness) and MAVLink tests, and
#   the .debs.
# Without OpenCV: Debian 12's libopencv-dev is not Multi-Arch: same, so its :arm64 package would
# remove the amd64 one that the native build needs; the arm64 build is configured with
# -Dopencv=disabled, which is the drone package set anyway (four elements, no weightoverlay).
set -euo pipefail
cd "$(dirname "$0")/.."
short=0
if [ "${1:-}" = --short ]; then
  short=1
  shift
fi
builddir=${1:-build-arm64}
out=${2:-out/arm64}
mkdir -p "$out"
out=$(cd "$out" && pwd)
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
t_all=$SECONDS

# --- 1. Packages -------------------------------------------------------------------------------
# A working set beside the amd64 packages of scripts/install-deps.sh. Every :arm64 package here is
# Multi-Arch: same, so it installs beside its amd64 twin (apt upgrades that twin to the same
# version where they differ, e.g. libc6). Not in the set, because they are not Multi-Arch: same
# and apt would remove the amd64 package (and libgstrtspserver-1.0-dev with it):
# libgstreamer-plugins-base1.0-dev:arm64 (unpacked into a private sysroot below instead),
# libopencv-dev:arm64 (not used), libgirepository1.0-dev:arm64 (no introspection: nogir).
packages=(
  crossbuild-essential-arm64 qemu-user-static
  libgstreamer1.0-dev:arm64 libgstreamer-plugins-base1.0-0:arm64 liborc-0.4-dev:arm64
  libglib2.0-dev:arm64 libgtest-dev:arm64
  gstreamer1.0-plugins-base:arm64 gstreamer1.0-plugins-good:arm64
  meson ninja-build pkgconf debhelper dh-sequence-gir dpkg-dev fakeroot lintian file
)
t=$SECONDS
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $SUDO dpkg --add-architecture arm64
fi
missing=()
for p in "${packages[@]}"; do
  [ "$p" = dh-sequence-gir ] && p=gobject-introspection # a virtual package: its provider
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ] || ! apt-cache show libc6:arm64 > /dev/null 2>&1; then
  echo "arm64: installing ${missing[*]:-(index only)}"
  $SUDO apt-get update -qq
  if [ ${#missing[@]} -gt 0 ]; then
    # Refuse any plan that removes a package (an amd64 -dev package the native build needs).
    plan=$(apt-get install -s --no-install-recommends "${missing[@]}")
    if echo "$plan" | grep '^Remv'; then
      echo "arm64: apt would remove the packages above; not installing" >&2
      exit 1
    fi
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" \
      > "$out/apt.log" 2>&1 || {
      tail -20 "$out/apt.log"
      exit 1
    }
  fi
fi
# The one -dev package that cannot be installed (not Multi-Arch: same): unpacked into a private
# sysroot, its .pc files pointed there and its .so links at the installed :arm64 libraries.
sysroot=$out/sysroot
pbver=$(dpkg-query -W -f='${Version}' libgstreamer-plugins-base1.0-0:arm64)
if [ "$(cat "$sysroot/.version" 2> /dev/null)" != "$pbver" ]; then
  rm -rf "$sysroot"
  mkdir -p "$sysroot/debs"
  (cd "$sysroot/debs" && apt-get download -q "libgstreamer-plugins-base1.0-dev:arm64=$pbver" 2>&1 |
    { grep -v '^W: Download is performed unsandboxed' || true; })
  dpkg -x "$sysroot"/debs/libgstreamer-plugins-base1.0-dev_*_arm64.deb "$sysroot"
  libdir=$sysroot/usr/lib/aarch64-linux-gnu
  sed -i "s|^prefix=/usr\$|prefix=$sysroot/usr|" "$libdir"/pkgconfig/*.pc
  for link in "$libdir"/*.so; do
    ln -sfn "/usr/lib/aarch64-linux-gnu/$(readlink "$link")" "$link"
  done
  echo "$pbver" > "$sysroot/.version"
fi
export PKG_CONFIG_PATH=$sysroot/usr/lib/aarch64-linux-gnu/pkgconfig
t_deps=$((SECONDS - t))
echo "arm64: packages and sysroot ready (${t_deps} s)"

# --- 2. Cross build ----------------------------------------------------------------------------
t=$SECONDS
opts=(--cross-file cross/arm64-debian.ini --buildtype=release --werror -Dtests=enabled -Dgst=enabled
  -Dintrospection=disabled -Dopencv=disabled -Ddocs=disabled -Dbench=disabled)
if [ -e "$builddir/meson-private/coredata.dat" ]; then
  meson setup --reconfigure "$builddir" "${opts[@]}" > "$out/configure.log"
else
  rm -rf "$builddir"
  meson setup "$builddir" "${opts[@]}" > "$out/configure.log"
fi
grep -E '^ +(GStreamer plugin|OpenCV|Tests|Element tests|Host machine cpu)' "$out/configure.log" || true
suites=(core gst mavlink)
[ "$short" -eq 1 ] || suites+=(pipeline)
# The tests of the chosen suites whose program is cross-built (meson runs those through the
# exe_wrapper). The others are host scripts that would load or read the arm64 objects with the
# host's python3, ldd or nm (core-isolation, plugin-needs-no-opencv, metapublish-pipelines,
# dlstreamer-roi-reader): scripts/test.sh runs them natively; the plugin's NEEDED entries are
# read with the cross readelf below instead. Only these programs (and the plugin) are built.
mapfile -t selected < <(meson introspect --tests "$builddir" | /usr/bin/python3 -c '
import json, os, sys
build, suites = os.path.abspath(sys.argv[1]), set(sys.argv[2:])
for t in json.load(sys.stdin):
    exe = t["cmd"][0] if t["cmd"] else ""
    if suites & {s.split(":")[-1] for s in t["suite"]} and exe.startswith(build + "/"):
        print(t["name"], os.path.relpath(exe, build))
' "$builddir" "${suites[@]}")
# --short leaves out the two core tests that take longest under emulation (core-scenes about
# 18 min, core-robust 5 min on the loaded 2-core machine); every test that compares an optimised
# path with its plain reference stays.
if [ "$short" -eq 1 ]; then
  mapfile -t selected < <(printf '%s\n' "${selected[@]}" | grep -vE '^core-(scenes|robust) ')
fi
mapfile -t tests < <(printf '%s\n' "${selected[@]}" | cut -d' ' -f1)
mapfile -t targets < <(printf '%s\n' "${selected[@]}" | cut -d' ' -f2 | sort -u)
ninja -C "$builddir" gst/libgstcolorhisttrack.so "${targets[@]}"
t_build=$((SECONDS - t))
file -b "$builddir/gst/libgstcolorhisttrack.so" | grep -q 'ARM aarch64' || {
  echo "arm64: the plugin is not an aarch64 binary" >&2
  exit 1
}
echo "arm64: cross build of the plugin and ${#targets[@]} test programs took ${t_build} s"

# --- 3. Tests under qemu-user ------------------------------------------------------------------
# meson test runs each cross-built test program through the cross file's exe_wrapper
# (qemu-aarch64-static); tests that are host scripts are left out (listed above). GStreamer
# scans plugins in-process (GST_REGISTRY_FORK=no): its scanner child is an arm64 program that
# the kernel could not start without binfmt.
t=$SECONDS
export GST_REGISTRY_FORK=no
export QEMU_LD_PREFIX=/
# Emulation is several times slower than the machine: the tests' deadlines stretch 10x (as under
# the sanitizers), which also skips the live-lateness tests (real time is not emulated), and the
# NULL <-> PLAYING storm makes 200 cycles (CI's sanitizer form) unless told otherwise.
export CHT_TEST_SLOWDOWN=${CHT_TEST_SLOWDOWN:-10} CHT_STRESS_CYCLES=${CHT_STRESS_CYCLES:-200}
rc=0
meson test -C "$builddir" --no-rebuild --print-errorlogs --num-processes 2 --timeout-multiplier 4 \
  "${tests[@]}" || rc=$?
t_test=$((SECONDS - t))
counts=$(/usr/bin/python3 scripts/testlog-counts.py "$builddir/meson-logs/testlog.json")
echo "arm64: under qemu-aarch64: $counts (${t_test} s)"
if aarch64-linux-gnu-readelf -d "$builddir/gst/libgstcolorhisttrack.so" | grep NEEDED | grep libopencv; then
  echo "arm64: the plugin module links OpenCV" >&2
  exit 1
fi
[ "$rc" -eq 0 ] || {
  echo "arm64: tests failed under qemu" >&2
  exit "$rc"
}

# --- 4. The arm64 .debs ------------------------------------------------------------------------
t=$SECONDS
. scripts/source-copy.sh
# nocheck: no tests at package time (they ran above); nogir: no introspection when cross
# building (g-ir-scanner would have to run the arm64 dumper); pkg.colorhisttrack.noopencv: no
# weightoverlay package. -d: libgstreamer-plugins-base1.0-dev:arm64 is in the sysroot, not
# installed, so dpkg-checkbuilddeps cannot see it.
profiles=nocheck,nogir,pkg.colorhisttrack.noopencv
echo "arm64: dpkg-buildpackage -a arm64 -P$profiles (log: $out/deb-build.log)"
if ! (cd "$src" && DH_MESON_CROSS_FILE=$PWD/cross/arm64-debian.ini DEB_BUILD_OPTIONS=nocheck \
  dpkg-buildpackage -a arm64 -P"$profiles" -d -us -uc -b) > "$out/deb-build.log" 2>&1; then
  tail -40 "$out/deb-build.log"
  echo "arm64: dpkg-buildpackage failed" >&2
  exit 1
fi
debs="$out/debs"
rm -rf "$debs"
mkdir -p "$debs"
mv "$work"/*.deb "$work"/*.changes "$work"/*.buildinfo "$debs"/
t_deb=$((SECONDS - t))
expected=(gstreamer1.0-colorhisttrack libgstcolorhisttrackmeta-1.0-0 libgstcolorhisttrackmeta-1.0-dev)
for p in "${expected[@]}"; do
  deb="$debs/${p}_${version}_arm64.deb"
  [ -f "$deb" ] || {
    echo "arm64: $p was not built" >&2
    exit 1
  }
  if dpkg-deb -f "$deb" Depends | grep -i opencv; then
    echo "arm64: $p depends on OpenCV" >&2
    exit 1
  fi
done
for deb in "$debs"/*.deb; do
  printf '%s %s bytes\n' "$(basename "$deb")" "$(stat -c %s "$deb")"
done
echo "arm64: .debs built in ${t_deb} s"
t=$SECONDS
lintian --pedantic --display-info --fail-on error,warning,pedantic \
  "$debs/colorhisttrack_${version}_arm64.changes" > "$out/lintian.txt" 2>&1 || {
  cat "$out/lintian.txt"
  echo "arm64: lintian --pedantic reports the tags above" >&2
  exit 1
}
echo "arm64: lintian --pedantic: no error, warning or pedantic tag on ${#expected[@]} packages" \
  "($(grep -c '^I:' "$out/lintian.txt" || true) informational) in $((SECONDS - t)) s"

# --- 5. The packaged plugin under qemu ---------------------------------------------------------
# The .debs unpacked into a scratch root; an arm64 program loads the packaged module from there
# and makes each of the four elements, runs a pipeline through colorhisttrack and finds no
# weightoverlay.
scratch="$work/root"
for deb in "$debs"/*.deb; do dpkg -x "$deb" "$scratch"; done
lib="$scratch/usr/lib/aarch64-linux-gnu"
cat > "$work/load.c" <<'C'
#include <gst/gst.h>
#include <gst/colorhisttrack/gstchttrackmeta.h>
int main (int argc, char **argv)
{
  gst_init (&argc, &argv);
  const char *names[] = { "colorhisttrack", "tileservo", "chtmetapublish", "mavlinkcamera" };
  for (unsigned i = 0; i < G_N_ELEMENTS (names); i++) {
    GstPluginFeature *f = gst_registry_lookup_feature (gst_registry_get (), names[i]);
    GstPlugin *p = f ? gst_plugin_feature_get_plugin (f) : NULL;
    if (!p || !g_str_has_prefix (gst_plugin_get_filename (p), argv[1])) {
      g_printerr ("%s: not found in %s\n", names[i], argv[1]);
      return 1;
    }
    g_print ("%s from %s\n", names[i], gst_plugin_get_filename (p));
    gst_object_unref (p);
    gst_object_unref (f);
  }
  if (gst_registry_lookup_feature (gst_registry_get (), "weightoverlay")) {
    g_printerr ("weightoverlay is there without OpenCV\n");
    return 1;
  }
  GstElement *pipe = gst_parse_launch ("videotestsrc pattern=ball num-buffers=10 ! "
      "video/x-raw,width=160,height=120 ! colorhisttrack roi=\"70,50,20,20\" ! fakesink", NULL);
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  GstMessage *m = gst_bus_timed_pop_filtered (GST_ELEMENT_BUS (pipe), 60 * GST_SECOND,
      GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
  int ok = m && GST_MESSAGE_TYPE (m) == GST_MESSAGE_EOS;
  GstBuffer *b = gst_buffer_new ();
  ok = ok && gst_buffer_add_cht_track_meta (b, 3, "person", 1, 2, 3, 4, 0.5,
      GST_CHT_TRACK_STATE_TRACKING, 0) && gst_buffer_get_cht_track_meta (b, 3);
  g_print ("pipeline through the packaged colorhisttrack: %s\n", ok ? "EOS" : "failed");
  return ok ? 0 : 1;
}
C
# shellcheck disable=SC2046 # word splitting of the flags is meant
aarch64-linux-gnu-gcc -Wall -Werror -o "$work/load" "$work/load.c" -I"$scratch/usr/include/gstreamer-1.0" \
  $(aarch64-linux-gnu-pkg-config --cflags --libs gstreamer-1.0 gstreamer-video-1.0) \
  -L"$lib" -lgstcolorhisttrackmeta-1.0
GST_PLUGIN_SYSTEM_PATH_1_0="$lib/gstreamer-1.0:/usr/lib/aarch64-linux-gnu/gstreamer-1.0" \
  GST_PLUGIN_PATH_1_0="" GST_REGISTRY_1_0="$work/registry.bin" LD_LIBRARY_PATH="$lib" \
  qemu-aarch64-static "$work/load" "$lib/gstreamer-1.0/"
echo "arm64: done in $((SECONDS - t_all)) s (packages ${t_deps} s, cross build ${t_build} s," \
  "tests under qemu ${t_test} s, .debs ${t_deb} s); tests: $counts"
