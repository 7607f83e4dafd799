#pragma once
/// @file cpu_dispatch.hpp
/// Internal to fabl_core: the run-time choice of instruction set for the few loops that carry the
/// per-frame and per-observation cost.
///
/// The library is built for the x86-64 baseline (SSE2), so that a package built on one machine runs on any
/// robot's CPU. FABL_DISPATCH in front of a function makes GCC compile it twice, for x86-64-v3 (AVX2, FMA)
/// and for the baseline, and the dynamic loader picks one for the CPU it runs on (an ifunc). Everywhere
/// else (other architectures, other compilers, or flags that already include AVX2) it is empty and the
/// function is compiled once, for the target the build chose. Consumers of the library see none of it.
/// The loops it marks are written as plain loops over independent lanes, so that either version
/// vectorises them and both add in the same order (only FMA contraction differs, at rounding level).

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__ELF__) && !defined(__AVX2__)
#define FABL_DISPATCH __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define FABL_DISPATCH
#endif
