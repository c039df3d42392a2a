#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Fails if the tracking core includes or links anything of GStreamer or GLib.
set -eu
src=$1
lib=$2
if grep -rnE '#\s*include\s*[<"](gst|glib|gobject|gio)' "$src"; then
  echo "core includes a GStreamer/GLib header" >&2
  exit 1
fi
if nm -C --undefined-only "$lib" | grep -E '\b(g_|gst_|gobject_)'; then
  echo "core library references GStreamer/GLib symbols" >&2
  exit 1
fi
echo "core is free of GStreamer and GLib: $(nm -C --defined-only "$lib" | grep -c ' T ') symbols checked"
