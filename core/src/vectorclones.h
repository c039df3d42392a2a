// SPDX-License-Identifier: LGPL-2.1-or-later
// CHT_VECTOR_CLONES: a function compiled three times, for x86-64-v4 (AVX-512), for AVX2 and for
// the baseline x86-64, the loader picking one for the CPU it runs on (GCC's target_clones, an
// ifunc). The template cue's loops are vectorised; AVX-512 runs them sixteen floats at a time,
// AVX2 eight, the baseline four. No fused multiply-add: the wider vectors do the same operations
// in the same order, each rounded once, so every clone gives the same results bit for bit (the
// FFT's and features' tests compare with the plain code with ==; a fused a * b + c would round
// once instead of twice). The build passes -ffp-contract=off, and tests/check-no-fma.sh fails
// if a fused instruction appears in the core anyway.
//
// CHT_VECTOR_CLONES_AVX2: the same without the AVX-512 clone, for a loop that GCC 12 compiles
// into fused instructions for x86-64-v4 whatever -ffp-contract says: it recognises
// conj(a) * b written out as a complex multiplication and emits vfmsubadd
// (CorrelationFilter::update; chtcost's boxes on vtest.avi changed, which is how it was found).
#pragma once

// Not under ThreadSanitizer: the loader runs an ifunc's resolver before TSan's runtime is up,
// and every program linking the core crashed at start (scripts/sanitize.sh thread). The
// baseline clone alone gives the same results.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)          \
    && !defined(__SANITIZE_THREAD__)
#define CHT_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#define CHT_VECTOR_CLONES_AVX2 __attribute__((target_clones("avx2", "default")))
// A helper of such a function, inlined into each clone (so compiled for its target too).
#define CHT_INLINE_INTO_CLONES __attribute__((always_inline)) inline
#else
#define CHT_VECTOR_CLONES
#define CHT_VECTOR_CLONES_AVX2
#define CHT_INLINE_INTO_CLONES inline
#endif
