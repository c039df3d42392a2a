#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# The one test command: installs the Debian packages, configures with warnings as errors,
# builds and runs every test. Usage: scripts/test.sh [build-dir]
# The default folder is the demo's (build): what scripts/demo.sh built there is reused.
set -euo pipefail
cd "$(dirname "$0")/.."
builddir=${1:-build}
./scripts/install-deps.sh
if [ -d "$builddir" ]; then
  meson setup --reconfigure "$builddir" --werror -Dtests=enabled -Dgst=enabled -Dintrospection=enabled
else
  meson setup "$builddir" --werror -Dtests=enabled -Dgst=enabled -Dintrospection=enabled
fi
meson compile -C "$builddir"
rc=0
meson test -C "$builddir" --print-errorlogs --num-processes 2 || rc=$?
# One closing line in the plain form any CI reads: "N passed, N failed, N skipped"; a test
# meant to fail that did (meson's EXPECTEDFAIL) is neither, and has a line of its own.
/usr/bin/python3 - "$builddir/meson-logs/testlog.json" <<'PY'
import json, sys
tests = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
results = [t["result"] for t in tests]
passed = sum(r == "OK" for r in results)
skipped = sum(r == "SKIP" for r in results)
expected = [t["name"] for t in tests if t["result"] == "EXPECTEDFAIL"]
failed = len(results) - passed - skipped - len(expected)
print(f"colorhisttrack: {passed} passed, {failed} failed, {skipped} skipped")
if expected:
    noun = "expected failure" if len(expected) == 1 else "expected failures"
    print(f"colorhisttrack: {len(expected)} {noun} (meant to fail, and did: {', '.join(expected)})")
PY
exit "$rc"
