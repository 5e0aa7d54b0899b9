#pragma once
// DSAA_ROW_KERNEL: a hot per-row loop compiled twice, for AVX2 and for baseline x86-64, the
// loader picking one (GCC function multiversioning). Without FMA both clones do the same IEEE
// operations element by element, so the results do not depend on the machine.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define DSAA_ROW_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define DSAA_ROW_KERNEL
#endif
