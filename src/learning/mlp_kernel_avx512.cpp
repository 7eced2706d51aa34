// The MLP kernel for AVX-512 (x86-64-v4: F, BW, CD, DQ, VL), compiled with -march=x86-64-v4
// (cmake/learning.cmake) and called only when the CPU has them (mlp_kernel.hpp). Eigen's namespace
// is renamed here so none of its AVX-512 code can stand in for the generic build's (see
// mlp_kernel_impl.hpp).
// GCC 12 reports "'__Y' is used uninitialized" inside its own AVX-512 intrinsics when Eigen's
// vectorised tanh is inlined (a known false positive of avx512fintrin.h); silence it for this
// file only. The pragmas must come before the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#define Eigen EdwaEigenAvx512
#define EDWA_MLP_KERNEL_RUN runAvx512
#define EDWA_MLP_KERNEL_FMA multiplyAddRateAvx512
#define EDWA_MLP_KERNEL_TANH tanhRateAvx512
#include "mlp_kernel_impl.hpp"
