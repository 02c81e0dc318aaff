#pragma once
// MILLSIM_LANE_CLONES before a function of lane loops compiles it for AVX-512, AVX2 and
// the x86-64 baseline, and the loader picks the widest the machine has (one build serves
// every x86-64 machine). The clones perform the same IEEE operations, and
// -ffp-contract=off forbids fusing them, so they give the same bits. Not under clang (its
// target_clones differs), and not under AddressSanitizer, as a precaution: the loader
// runs the clones' resolvers before the sanitizer's runtime starts.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define MILLSIM_LANE_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define MILLSIM_LANE_CLONES
#endif
