#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# clang's thread-safety analysis over the GStreamer side: every gst/ source of the build is
# compiled again with clang++ -fsyntax-only -Wthread-safety -Werror=thread-safety (the build's
# own flags otherwise), so a guarded field (CHT_GUARDED_BY, gst/common/chtmutex.h) touched
# without its lock fails. Any compiler may have made the build; only clang++ checks.
# Usage: check-thread-safety.sh BUILD-DIR [CLANG++]
set -euo pipefail
build=$1 clang=${2:-clang++}
exec /usr/bin/python3 - "$build" "$clang" <<'PY'
import json, os, shlex, subprocess, sys
build, clang = sys.argv[1], sys.argv[2]
commands = json.load(open(os.path.join(build, "compile_commands.json")))
drop_with_arg = {"-o", "-MF", "-MQ", "-MT"}
drop = {"-Werror", "-Wall", "-Wextra", "-MD", "-Winvalid-pch", "-fdiagnostics-color=always"}
failed = checked = 0
seen = set()
for c in commands:
    source = os.path.normpath(os.path.join(c["directory"], c["file"]))
    rel = os.path.relpath(source, os.path.join(build, ".."))
    if not rel.startswith("gst/") or not rel.endswith(".cpp") or source in seen:
        continue
    seen.add(source)
    args = shlex.split(c["command"])[1:]
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            continue
        if a in drop_with_arg:
            skip = True
            continue
        if a in drop or a == "-c":
            continue
        out.append(a)
    cmd = [clang] + out + ["-fsyntax-only", "-Wno-unknown-warning-option", "-Wthread-safety",
                           "-Werror=thread-safety"]
    r = subprocess.run(cmd, cwd=c["directory"], capture_output=True, text=True)
    checked += 1
    if r.returncode != 0:
        failed += 1
        sys.stderr.write(f"--- {rel}\n{r.stderr}")
print(f"thread-safety: {checked} gst/ sources checked, {failed} failed")
sys.exit(1 if failed or not checked else 0)
PY
