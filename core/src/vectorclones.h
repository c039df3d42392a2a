// SPDX-License-Identifier: LGPL-2.1-or-later
// CHT_VECTOR_CLONES: a function compiled twice, for AVX2 and for the baseline x86-64, the
// loader picking one for the CPU it runs on (GCC's target_clones, an ifunc). The template
// cue's loops are vectorised; AVX2 runs them eight floats at a time instead of four. No FMA:
// the wider vectors do the same operations in the same order, each rounded once, so both
// clones give the same results bit for bit (the FFT's and features' tests compare with the
// plain code with ==; a fused a * b + c would round once instead of twice).
#pragma once

// Not under ThreadSanitizer: the loader runs an ifunc's resolver before TSan's runtime is up,
// and every program linking the core crashed at start (scripts/sanitize.sh thread). The
// baseline clone alone gives the same results.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)          \
    && !defined(__SANITIZE_THREAD__)
#define CHT_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
// A helper of such a function, inlined into each clone (so compiled for its target too).
#define CHT_INLINE_INTO_CLONES __attribute__((always_inline)) inline
#else
#define CHT_VECTOR_CLONES
#define CHT_INLINE_INTO_CLONES inline
#endif
