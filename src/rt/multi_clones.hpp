#pragma once
// The channel loops of the multi-channel streams are written so that the compiler vectorizes
// them; on x86 the hot ones are cloned for AVX2 and AVX-512 and chosen at run time. GCC compiles
// the AVX-512 clone with FMA, so posicast_rt is built with -ffp-contract=off (CMakeLists.txt): no
// a * b + c is fused, and every lane rounds as the single-channel streams do.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define POSICAST_MULTI_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define POSICAST_MULTI_CLONES
#endif
