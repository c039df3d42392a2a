#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Builds with AddressSanitizer and UndefinedBehaviorSanitizer and runs the core, element and
# pipeline tests under them. Plugins are loaded in-process (GST_REGISTRY_FORK=no): the plugin
# scanner is a separate, uninstrumented program that cannot load an instrumented plugin.
# Usage: scripts/sanitize.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
builddir=$(realpath -m "${1:-build-asan}")
./scripts/install-deps.sh
[ -f "$builddir/build.ninja" ] || meson setup "$builddir" -Db_sanitize=address,undefined \
  -Dbuildtype=debugoptimized -Dtests=enabled -Dgst=enabled
meson compile -C "$builddir"
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export GST_REGISTRY_FORK=no GST_PLUGIN_PATH_1_0="$builddir/gst"
export GST_REGISTRY_1_0="$builddir/registry-sanitize.bin"
for t in "$builddir"/tests/test-core-*[!p]; do
  "$t" --gtest_brief=1
done
for t in "$builddir"/tests/gst/test-gst-*[!p]; do
  "$t" --gtest_brief=1
done
echo "sanitizers: every test binary passed"
