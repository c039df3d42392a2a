#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Builds the Debian packages (dpkg-buildpackage -us -uc -b) from a copy of the working tree into
# OUT_DIR (default out/deb), runs lintian --pedantic on them (any error, warning or pedantic tag
# fails), lists their contents, unpacks them into a scratch root and checks there that
# gst-inspect-1.0 finds the four elements of the main package with the overlay package absent
# and nothing of OpenCV linked or depended on, then weightoverlay once the overlay package is
# added, that Python reads the metas through the packaged typelib and that a C program builds
# against the -dev package with the .pc file's Cflags and #include <gst/colorhisttrack/...>.
# Usage: scripts/deb.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/deb}
mkdir -p "$out"
out=$(cd "$out" && pwd)
multiarch=$(dpkg-architecture -qDEB_HOST_MULTIARCH)
# A copy of the tracked and untracked-but-not-ignored files: no build dirs, no out/.
. scripts/source-copy.sh

echo "deb: building colorhisttrack $version (log: $out/build.log)"
if ! (cd "$src" && dpkg-buildpackage -us -uc -b) > "$out/build.log" 2>&1; then
  tail -40 "$out/build.log"
  echo "deb: dpkg-buildpackage failed" >&2
  exit 1
fi
# Fortify is on (hardening=+all): every compile line of the plugin modules and the meta
# library carries it (lintian's hardening-no-fortify-functions on libgstcolorhisttrack.so is
# overridden for that reason: debian/gstreamer1.0-colorhisttrack.lintian-overrides).
compiles=$(grep -E -- '-o gst/libgst(colorhisttrack|chtoverlay|colorhisttrackmeta-1.0)[^ ]*\.o ' "$out/build.log" || true)
if [ -z "$compiles" ] || echo "$compiles" | grep -vq -- '-D_FORTIFY_SOURCE=[23]'; then
  echo "deb: a compile line of the plugins or the meta library lacks -D_FORTIFY_SOURCE" >&2
  exit 1
fi
echo "deb: $(echo "$compiles" | wc -l) compile lines of the plugins and the meta library, all with -D_FORTIFY_SOURCE"
rm -f "$out"/*.deb
mv "$work"/*.deb "$work"/*.changes "$work"/*.buildinfo "$out"/

expected=(gstreamer1.0-colorhisttrack gstreamer1.0-colorhisttrack-overlay libgstcolorhisttrackmeta-1.0-0
  libgstcolorhisttrackmeta-1.0-dev gir1.2-gstcht-1.0)
: > "$out/contents.txt"
for p in "${expected[@]}"; do
  deb=$(ls "$out/${p}_${version}_"*.deb)
  {
    echo "== $(basename "$deb")"
    dpkg-deb -f "$deb" Depends | sed 's/^/Depends: /'
    dpkg-deb -c "$deb" | awk '{print $6, $7, $8}' | sed 's|^\./|/|'
    echo
  } >> "$out/contents.txt"
done
ls -l "$out"/*.deb

# lintian --pedantic: every tag but the informational ones fails (a few seconds per package).
if command -v lintian > /dev/null; then
  lintian --pedantic --display-info --fail-on error,warning,pedantic \
    "$out"/colorhisttrack_"${version}"_*.changes > "$out/lintian.txt" 2>&1 || {
    cat "$out/lintian.txt"
    echo "deb: lintian --pedantic reports the tags above" >&2
    exit 1
  }
  echo "deb: lintian --pedantic: no error, warning or pedantic tag on ${#expected[@]} packages" \
    "($(grep -c '^I:' "$out/lintian.txt" || true) informational, in $out/lintian.txt)"
else
  echo "deb: lintian not installed: packages not linted (scripts/install-deps.sh installs it)"
fi

# Scratch root: the packages unpacked, nothing of the machine's install touched; first without
# the overlay package, as a user who wants no OpenCV installs them.
scratch="$work/root"
for deb in "$out"/*.deb; do
  case $(basename "$deb") in gstreamer1.0-colorhisttrack-overlay_*) continue ;; esac
  dpkg -x "$deb" "$scratch"
done
lib="$scratch/usr/lib/$multiarch"
export GST_PLUGIN_SYSTEM_PATH_1_0="$lib/gstreamer-1.0:/usr/lib/$multiarch/gstreamer-1.0"
export GST_PLUGIN_PATH_1_0="" GST_PLUGIN_PATH=""
export GST_REGISTRY_1_0="$work/registry.bin"
export LD_LIBRARY_PATH="$lib"
export GI_TYPELIB_PATH="$lib/girepository-1.0"
inspect() { # element module: gst-inspect-1.0 finds element in the scratch root's module
  local info
  info=$(gst-inspect-1.0 "$1") || { echo "deb: gst-inspect-1.0 finds no $1" >&2; exit 1; }
  echo "$info" | grep -Eq "Filename *$lib/gstreamer-1.0/libgst$2.so" || {
    echo "$info" | grep Filename
    echo "deb: $1 was not loaded from the scratch root" >&2
    exit 1
  }
}
for element in colorhisttrack tileservo mavlinkcamera chtmetapublish; do
  inspect "$element" colorhisttrack
done
if gst-inspect-1.0 weightoverlay > /dev/null 2>&1; then
  echo "deb: weightoverlay is there without the overlay package" >&2
  exit 1
fi
# Without OpenCV: no library of the main package links it (ldd resolves the whole tree), and no
# package but the overlay's depends on it.
for so in "$lib"/gstreamer-1.0/libgstcolorhisttrack.so "$lib"/libgstcolorhisttrackmeta-1.0.so.0; do
  if ldd "$so" | grep -i opencv; then
    echo "deb: $(basename "$so") links OpenCV" >&2
    exit 1
  fi
done
for p in "${expected[@]}"; do
  [ "$p" = gstreamer1.0-colorhisttrack-overlay ] && continue
  if dpkg-deb -f "$(ls "$out/${p}_${version}_"*.deb)" Depends | grep -i opencv; then
    echo "deb: $p depends on OpenCV" >&2
    exit 1
  fi
done
echo "deb: without the overlay package gst-inspect-1.0 finds colorhisttrack, tileservo," \
  "mavlinkcamera and chtmetapublish, and no weightoverlay; ldd and Depends show no OpenCV"
dpkg -x "$(ls "$out/gstreamer1.0-colorhisttrack-overlay_${version}_"*.deb)" "$scratch"
rm -f "$GST_REGISTRY_1_0"
inspect weightoverlay chtoverlay
ldd "$lib/gstreamer-1.0/libgstchtoverlay.so" | grep -q libopencv_core || {
  echo "deb: the overlay module does not link OpenCV?" >&2
  exit 1
}
echo "deb: with gstreamer1.0-colorhisttrack-overlay added, gst-inspect-1.0 finds weightoverlay too"

# The packaged typelib and library from Python, and a real pipeline through the packaged plugin.
/usr/bin/python3 - "$lib" <<'PY'
import sys
import gi
gi.require_version("Gst", "1.0")
gi.require_version("GstCht", "1.0")
from gi.repository import Gst, GstCht
Gst.init(None)
p = Gst.parse_launch("videotestsrc pattern=ball num-buffers=10 ! video/x-raw,width=320,height=240 ! "
                     'colorhisttrack roi="150,110,30,30" ! fakesink name=s')
seen = []
p.get_by_name("s").get_static_pad("sink").add_probe(
    Gst.PadProbeType.BUFFER,
    lambda pad, info: (seen.append(GstCht.buffer_get_cht_fingerprint_meta_for_id(info.get_buffer(), 1)),
                       Gst.PadProbeReturn.OK)[1])
p.set_state(Gst.State.PLAYING)
msg = p.get_bus().timed_pop_filtered(30 * Gst.SECOND, Gst.MessageType.EOS | Gst.MessageType.ERROR)
p.set_state(Gst.State.NULL)
assert msg and msg.type == Gst.MessageType.EOS, "pipeline through the packaged plugin failed"
assert len(seen) == 10 and all(seen), "no fingerprint meta read through the packaged typelib"
b = Gst.Buffer.new()
m = GstCht.buffer_add_cht_track_meta(b, 7, "car", 1, 2, 3, 4, 0.5, GstCht.TrackState.LOST, 0)
assert (m.id, m.get_label(), m.state) == (7, "car", GstCht.TrackState.LOST)
print("deb: Python reads both metas through the packaged GstCht-1.0 typelib")
PY

# The -dev package: a C program against its header and library, with the packaged .pc file's
# Cflags (its ${includedir} moved into the scratch root) and the headers' prefix.
cat > "$work/meta.c" <<'C'
#include <gst/colorhisttrack/gstchttrackmeta.h>
#include <gst/colorhisttrack/gstchtfingerprintmeta.h>
#include <gst/colorhisttrack/chtcommand.h>
int main (void)
{
  gst_init (NULL, NULL);
  GstBuffer *b = gst_buffer_new ();
  gst_buffer_add_cht_track_meta (b, 3, "person", 1, 2, 3, 4, 0.5, GST_CHT_TRACK_STATE_TRACKING, 0);
  int ok = gst_buffer_get_cht_track_meta (b, 3) != NULL;
  gst_buffer_unref (b);
  return ok ? 0 : 1;
}
C
pc="$lib/pkgconfig/gstreamer-colorhisttrack-meta-1.0.pc"
pc_cflags=$(sed -n 's/^Cflags: //p' "$pc")
[ "$pc_cflags" = '-I${includedir}/gstreamer-1.0' ] || {
  echo "deb: the .pc file's Cflags are \"$pc_cflags\", expected -I\${includedir}/gstreamer-1.0" >&2
  exit 1
}
# shellcheck disable=SC2046 # word splitting of the flags is meant
cc -Wall -Werror -o "$work/meta" "$work/meta.c" ${pc_cflags//'${includedir}'/$scratch/usr/include} \
  $(pkg-config --cflags gstreamer-1.0 gstreamer-video-1.0) -L"$lib" -lgstcolorhisttrackmeta-1.0 \
  $(pkg-config --libs gstreamer-1.0)
"$work/meta"
grep -q '<c:include name="gst/colorhisttrack/gstchttrackmeta.h"/>' "$scratch/usr/share/gir-1.0/GstCht-1.0.gir" || {
  echo "deb: the .gir does not name gst/colorhisttrack/gstchttrackmeta.h as its C include" >&2
  exit 1
}
echo "deb: a C program builds with the .pc file's Cflags (#include <gst/colorhisttrack/...>) and runs"

echo "deb: packages and their contents in $out (contents.txt)"
