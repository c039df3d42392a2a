#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# One line of counts from meson's testlog.json, for the scripts that run a second build's tests
# (arm64.sh, no-opencv.sh): "N tests: P passed, F failed, S skipped, X expected failures".
import json
import sys

tests = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
r = [t["result"] for t in tests]
ok, skip, xfail = r.count("OK"), r.count("SKIP"), r.count("EXPECTEDFAIL")
print(f"{len(r)} tests: {ok} passed, {len(r) - ok - skip - xfail} failed, {skip} skipped, "
      f"{xfail} expected failures")
