#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# The one test command: installs the Debian packages, configures with warnings as errors,
# builds and runs every test. Usage: scripts/test.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
builddir=${1:-build-test}
./scripts/install-deps.sh
if [ -d "$builddir" ]; then
  meson setup --reconfigure "$builddir" --werror -Dtests=enabled -Dgst=enabled
else
  meson setup "$builddir" --werror -Dtests=enabled -Dgst=enabled
fi
meson compile -C "$builddir"
meson test -C "$builddir" --print-errorlogs --num-processes 2
