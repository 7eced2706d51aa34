// The MLP kernel for AVX2 + FMA (x86-64-v3), compiled with -march=x86-64-v3 (cmake/learning.cmake)
// and called only when the CPU has them (mlp_kernel.hpp). Eigen's namespace is renamed here so
// none of its AVX2 code can stand in for the generic build's (see mlp_kernel_impl.hpp).
#define Eigen EdwaEigenAvx2
#define EDWA_MLP_KERNEL_RUN runAvx2
#define EDWA_MLP_KERNEL_FMA multiplyAddRateAvx2
#define EDWA_MLP_KERNEL_TANH tanhRateAvx2
#include "mlp_kernel_impl.hpp"
