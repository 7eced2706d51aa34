// The MLP kernel for the build's target instruction set (mlp_kernel.hpp).
// GCC 12 reports "'__Y' is used uninitialized" inside its own AVX-512 intrinsics when Eigen's
// vectorised tanh is inlined (a known false positive of avx512fintrin.h; seen here when the build
// targets AVX-512 with EDWA_NATIVE_ARCH); the pragmas must come before the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#define EDWA_MLP_KERNEL_RUN runGeneric
#define EDWA_MLP_KERNEL_FMA multiplyAddRateGeneric
#define EDWA_MLP_KERNEL_TANH tanhRateGeneric
#include "mlp_kernel_impl.hpp"

namespace edwa::mlp_kernel {
int genericWidth() { return kPacketSize; }
}  // namespace edwa::mlp_kernel
