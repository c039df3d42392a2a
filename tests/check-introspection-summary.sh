#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# With -Dintrospection=auto and gobject-introspection missing, meson's configure summary says the
# typelib is skipped (it used to be skipped in silence). "Missing" is a pkg-config path that has
# every .pc file of this machine but gobject-introspection-1.0's; only the plugin is configured.
# Usage: check-introspection-summary.sh SOURCE_ROOT
set -euo pipefail
src=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/pc"
IFS=: read -ra dirs <<< "$(pkg-config --variable pc_path pkg-config)"
for d in "${dirs[@]}"; do
  [ -d "$d" ] || continue
  for pc in "$d"/*.pc; do
    [ -e "$pc" ] || continue
    case $(basename "$pc") in gobject-introspection-*.pc) continue ;; esac
    [ -e "$work/pc/$(basename "$pc")" ] || ln -s "$pc" "$work/pc/"
  done
done
run() { # label, then meson setup options
  local label=$1
  shift
  PKG_CONFIG_LIBDIR="$work/pc" PKG_CONFIG_PATH="" meson setup "$work/build-$label" "$src" \
    -Dgst=enabled -Dtests=disabled -Dexamples=disabled -Ddocs=disabled -Dbench=disabled "$@" \
    > "$work/$label.log" 2>&1
}
run auto -Dintrospection=auto || { tail -20 "$work/auto.log"; echo "FAIL: configure failed"; exit 1; }
line=$(grep -E '^ *Introspection *:' "$work/auto.log" || true)
echo "auto, gobject-introspection hidden: ${line:-<no Introspection line>}"
echo "$line" | grep -q 'not found' || { echo "FAIL: the summary does not say the typelib is skipped"; exit 1; }
