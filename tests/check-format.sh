#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Fails if a C++ file of the project differs from what .clang-format makes of it.
set -eu
cd "$1"
bad=0
while IFS= read -r f; do
  if ! clang-format --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f" >&2
    bad=$((bad + 1))
  fi
done < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.h' 2>/dev/null || find core gst tests examples -name '*.cpp' -o -name '*.h')
[ "$bad" -eq 0 ] && echo "all C++ files match .clang-format"
exit "$bad"
