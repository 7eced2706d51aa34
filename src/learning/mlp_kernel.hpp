// The MLP kernel behind MlpEvaluator, compiled once per instruction set and chosen at run time
// (mlp_evaluator.cpp): `generic` for the build's target (x86-64's SSE2 unless EDWA_NATIVE_ARCH),
// and on x86-64 also `avx2` (x86-64-v3: AVX2 + FMA) and `avx512` (x86-64-v4: AVX-512 F/BW/CD/DQ/VL),
// each in its own translation unit (mlp_kernel_avx2.cpp, mlp_kernel_avx512.cpp) so the binary
// runs on any x86-64 and takes the widest vectors the CPU has. Plain pointers only: this header
// is shared by code compiled for different instruction sets and must not pull in Eigen.
#pragma once

#include <cstddef>
#include <cstdint>

namespace edwa::mlp_kernel {

constexpr int kMaxTile = 64;      // samples per tile of the widest kernel (AVX-512: 4 × 16)
constexpr int kAlignBytes = 64;   // tile buffers are aligned for AVX-512 loads
constexpr int kRowBlock = 5;      // neurons per register block (every kernel), see Args::weights

struct Args {
  // The model: n_layers dense layers, layer l with rows[l] neurons, tanh on all but the last;
  // standardisation as training did. Weights packed by blocks of kRowBlock neurons (the last block
  // the remaining R < kRowBlock): block o (its first neuron) starts at o × input width, and holds
  // for each input i the block's R weights W(o..o+R−1, i) side by side, i.e. W(o + r, i) at
  // o·n + i·R + r (n the layer's input width), so that each step of the kernel reads adjacent floats.
  int n_in = 0, n_out = 0, n_layers = 0;
  const float* const* weights = nullptr;
  const float* const* biases = nullptr;
  const int* rows = nullptr;
  const float *in_mean = nullptr, *in_scale = nullptr, *out_mean = nullptr, *out_std = nullptr;
  // Scratch: two tiles of (widest layer × kMaxTile) floats, aligned to kAlignBytes, and kMaxTile flags.
  float *tile_a = nullptr, *tile_b = nullptr;
  std::uint8_t* tile_ok = nullptr;
  // The batch: n samples, sample c's inputs at in + c·in_stride, its outputs at out + c·out_stride.
  const float* in = nullptr;
  std::ptrdiff_t in_stride = 0, n = 0;
  float* out = nullptr;
  std::ptrdiff_t out_stride = 0;
  std::uint8_t* valid = nullptr;  // n flags: 1 valid, 0 not finite (outputs set to 0)
};

// Each returns the number of invalid samples. The avx2/avx512 ones exist only on x86-64 and
// may only be called on a CPU that has the instructions (cpuHas below).
// multiplyAddRate*: floats multiply-added per second of this thread's CPU time with the kernel's
// vectors, over `iterations` rounds of 16 (AVX-512) or 12 independent packet multiply-adds (what the kernel can
// reach at best). tanhRate*: tanh values per second of CPU time of the kernel's activation pass,
// over `iterations` passes over a tile of 40 neurons.
int runGeneric(const Args& a);
double multiplyAddRateGeneric(long iterations);
double tanhRateGeneric(long iterations);
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define EDWA_MLP_KERNEL_X86 1
int runAvx2(const Args& a);
double multiplyAddRateAvx2(long iterations);
double tanhRateAvx2(long iterations);
int runAvx512(const Args& a);
double multiplyAddRateAvx512(long iterations);
double tanhRateAvx512(long iterations);
#endif

// The SIMD width (floats per vector) each was compiled for.
int genericWidth();

}  // namespace edwa::mlp_kernel
