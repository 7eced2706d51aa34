// The MLP kernel's body, included once per instruction set by mlp_kernel_{generic,avx2,avx512}.cpp
// (see mlp_kernel.hpp). The including file defines EDWA_MLP_KERNEL_RUN and EDWA_MLP_KERNEL_FMA
// (the functions' names) and,
// for the instruction sets beyond the build's target, renames Eigen's namespace first so that
// Eigen's inline templates compiled for AVX2 or AVX-512 can never be merged by the linker into
// code that runs on a CPU without them.
//
// Why not Eigen's matrix product: with layers of 20-40 neurons, Eigen's GEMM spends its time
// packing; this kernel keeps a tile of samples in vector registers (Eigen's packet primitives, so
// it vectorises for SSE, AVX or AVX-512 alike) and applies Eigen's vectorised tanh in place. Each
// sample stays in its own SIMD lane: a NaN sample cannot spill into its neighbours.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Core>

#include "mlp_kernel.hpp"

namespace edwa::mlp_kernel {
namespace {

namespace ei = Eigen::internal;
using Packet = ei::packet_traits<float>::type;
constexpr int kPacketSize = ei::packet_traits<float>::size;
// Register blocking: kRowBlock neurons × kTilePackets packets of samples are accumulated in
// registers (5 × 4 = 20 of AVX-512's 32 vector registers; 5 × 2 of AVX's 16).
constexpr int kTilePackets = kPacketSize >= 16 ? 4 : (kPacketSize > 1 ? 2 : 8);
constexpr int kTile = kTilePackets * kPacketSize;  // samples per tile
constexpr int kRowBlock = 5;
static_assert(kRowBlock == 5, "denseLayer handles a remainder of up to 4 neurons");
static_assert(kTile <= kMaxTile, "the tile buffers hold kMaxTile samples");

// out[o][s] = act(b[o] + Σ_i w[o][i] in[i][s]) for R neurons starting at `w` (rows of n_in) and the
// first S packets of samples of the tile.
template <int R, int S, bool kTanh>
inline void neuronBlock(const float* w, const float* b, int n_in, const float* in, float* out) {
  Packet acc[R][S];
  for (int r = 0; r < R; ++r)
    for (int s = 0; s < S; ++s) acc[r][s] = ei::pset1<Packet>(b[r]);
  for (int i = 0; i < n_in; ++i) {
    Packet x[S];
    for (int s = 0; s < S; ++s) x[s] = ei::pload<Packet>(in + i * kTile + s * kPacketSize);
    for (int r = 0; r < R; ++r) {
      const Packet wv = ei::pset1<Packet>(w[r * n_in + i]);
      for (int s = 0; s < S; ++s) acc[r][s] = ei::pmadd(wv, x[s], acc[r][s]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int s = 0; s < S; ++s)
      ei::pstore(out + r * kTile + s * kPacketSize, kTanh ? ei::ptanh(acc[r][s]) : acc[r][s]);
}

template <int S, bool kTanh>
void denseLayer(const float* w, const float* b, int n_in, int n_out, const float* in, float* out) {
  int o = 0;
  for (; o + kRowBlock <= n_out; o += kRowBlock)
    neuronBlock<kRowBlock, S, kTanh>(w + o * n_in, b + o, n_in, in, out + o * kTile);
  // The remaining 0-4 neurons in one block: independent accumulators hide the FMA latency.
  const float *wo = w + o * n_in, *bo = b + o;
  float* oo = out + o * kTile;
  switch (n_out - o) {
    case 4: neuronBlock<4, S, kTanh>(wo, bo, n_in, in, oo); break;
    case 3: neuronBlock<3, S, kTanh>(wo, bo, n_in, in, oo); break;
    case 2: neuronBlock<2, S, kTanh>(wo, bo, n_in, in, oo); break;
    case 1: neuronBlock<1, S, kTanh>(wo, bo, n_in, in, oo); break;
    default: break;
  }
}

// All layers over the tile in a.tile_a; returns the buffer holding the output layer's result.
template <int S>
const float* runTile(const Args& a) {
  float* x = a.tile_a;
  float* y = a.tile_b;
  int width = a.n_in;
  for (int l = 0; l < a.n_layers; ++l) {
    if (l + 1 < a.n_layers) denseLayer<S, true>(a.weights[l], a.biases[l], width, a.rows[l], x, y);
    else denseLayer<S, false>(a.weights[l], a.biases[l], width, a.rows[l], x, y);
    std::swap(x, y);
    width = a.rows[l];
  }
  return x;
}

}  // namespace

double EDWA_MLP_KERNEL_FMA(long iterations) {
  // 12 independent chains of packet multiply-adds, so that latency does not count.
  const Packet m = ei::pset1<Packet>(0.999f), c = ei::pset1<Packet>(1e-3f);
  Packet y[12];
  for (int j = 0; j < 12; ++j) y[j] = ei::pset1<Packet>(0.1f * static_cast<float>(j));
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < iterations; ++k) {
#pragma GCC unroll 12
    for (int j = 0; j < 12; ++j) y[j] = ei::pmadd(y[j], m, c);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Packet sum = y[0];
  for (int j = 1; j < 12; ++j) sum = ei::padd(sum, y[j]);
  volatile float keep = ei::predux(sum);  // keeps the loop
  (void)keep;
  return 12.0 * kPacketSize * static_cast<double>(iterations) / elapsed;
}

int EDWA_MLP_KERNEL_RUN(const Args& a) {
  int invalid = 0;
  for (std::ptrdiff_t c0 = 0; c0 < a.n; c0 += kTile) {
    const int count = static_cast<int>(std::min<std::ptrdiff_t>(kTile, a.n - c0));
    // Gather the tile feature-major and standardise it as training did, (x − mean)/std (here times
    // 1/std: within an ulp). `probe` turns NaN for a sample with any non-finite value (inf·0, NaN·0).
    float* x = a.tile_a;
    for (int s = 0; s < count; ++s) {
      const float* column = a.in + (c0 + s) * a.in_stride;
      float probe = 0.0f;
      for (int i = 0; i < a.n_in; ++i) {
        const float z = (column[i] - a.in_mean[i]) * a.in_scale[i];
        probe += z * 0.0f;
        x[i * kTile + s] = z;
      }
      a.tile_ok[s] = probe == probe;
    }
    const int packets = (count + kPacketSize - 1) / kPacketSize;
    for (int s = count; s < packets * kPacketSize; ++s)
      for (int i = 0; i < a.n_in; ++i) x[i * kTile + s] = 0.0f;
    // Short tiles (small batches, the last tile) run a narrower kernel: fewer wasted lanes.
    const float* y = packets <= 1                   ? runTile<1>(a)
                     : packets <= kTilePackets / 2 ? runTile<kTilePackets / 2>(a)
                                                    : runTile<kTilePackets>(a);
    for (int s = 0; s < count; ++s) {
      bool ok = a.tile_ok[s] != 0;
      float* column = a.out + (c0 + s) * a.out_stride;
      for (int o = 0; o < a.n_out; ++o) {
        const float v = y[o * kTile + s] * a.out_std[o] + a.out_mean[o];
        ok = ok && std::isfinite(v);
        column[o] = v;
      }
      if (!ok) {
        for (int o = 0; o < a.n_out; ++o) column[o] = 0.0f;
        ++invalid;
      }
      a.valid[c0 + s] = ok ? 1 : 0;
    }
  }
  return invalid;
}

}  // namespace edwa::mlp_kernel
