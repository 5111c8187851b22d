// PT_WIDE_VECTORS before a function whose loops vectorise: GCC compiles it twice, for AVX2 and
// for any x86-64, and the loader picks the one the processor can run (target_clones). Both do
// the same IEEE operations on every value, a lane of a wider vector as a narrower one would,
// and neither may fuse a multiply and an add (AVX2 has no FMA, and -ffp-contract=off, set for
// every target in CMakeLists.txt, forbids it anyway): every value is the same bit for bit.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PT_WIDE_VECTORS [[gnu::target_clones("avx2", "default")]]
#else
#define PT_WIDE_VECTORS
#endif
