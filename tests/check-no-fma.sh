#!/usr/bin/env bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Fails if the tracking core holds a fused multiply-add instruction. Every vector clone must give
# the plain code's results bit for bit (core/src/vectorclones.h), and a fused a * b + c rounds
# once where the plain code rounds twice. -ffp-contract=off forbids contraction, but GCC 12 still
# emitted vfmsubadd for a complex product in an x86-64-v4 clone; this catches any such case on
# the CPU that builds, whichever clone its own CPU would run.
set -eu
lib=$1
if ! objdump -f "$lib" 2>/dev/null | grep -q 'architecture: i386:x86-64'; then
  echo "not an x86-64 library: skipped (the clones are x86-64 only)"
  exit 77
fi
pattern='[[:space:]]vfn?m(add|sub|addsub|subadd)[0-9][0-9][0-9][ps][sdh][[:space:]]'
found=$(objdump -d --no-show-raw-insn "$lib" | awk -v p="$pattern" '
  /^[0-9a-f]+ <.*>:$/ { fn = $2 }
  $0 ~ p { print fn }' | sort | uniq -c)
if [ -n "$found" ]; then
  echo "fused multiply-add instructions in the core (count, function):" >&2
  echo "$found" >&2
  exit 1
fi
echo "no fused multiply-add in $(objdump -d "$lib" | grep -c '^[0-9a-f]* <') functions of the core"
