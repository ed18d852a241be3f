#pragma once

#include <cstdint>

/// Cell-wise kernels are written once on 8-lane vectors (GCC vector extensions) and compiled
/// twice, for baseline x86-64 and for AVX2, with the CPU picking the clone when the library
/// loads. Results do not depend on the clone: the kernels use only lane-wise operations and
/// reductions in a fixed lane order, and neither clone may contract a multiply-add into an FMA
/// (AVX2 does not imply FMA; the project builds with -ffp-contract=off). Configure with
/// -DGRIDFUSE_SIMD_CLONES=OFF to build the baseline code only.
// Clones dispatch through an ELF ifunc, which glibc provides (and musl does not). GCC only: clang
// refuses target_clones on the noinline kernels (and builds the baseline code).
#if defined(__x86_64__) && defined(__ELF__) && defined(__GLIBC__) && \
    !defined(GRIDFUSE_NO_SIMD_CLONES) && defined(__GNUC__) && !defined(__clang__)
#define GRIDFUSE_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GRIDFUSE_SIMD_CLONES
#endif

namespace gridfuse::simd {

inline constexpr int kLanes = 8;
typedef std::int32_t I8 __attribute__((vector_size(32)));
typedef float F8 __attribute__((vector_size(32)));

}  // namespace gridfuse::simd
