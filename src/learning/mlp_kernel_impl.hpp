// The MLP kernel's body, included once per instruction set by mlp_kernel_{generic,avx2,avx512}.cpp
// (see mlp_kernel.hpp). The including file defines EDWA_MLP_KERNEL_RUN and EDWA_MLP_KERNEL_FMA
// (the functions' names) and,
// for the instruction sets beyond the build's target, renames Eigen's namespace first so that
// Eigen's inline templates compiled for AVX2 or AVX-512 can never be merged by the linker into
// code that runs on a CPU without them.
//
// Why not Eigen's matrix product: with layers of 20-40 neurons, Eigen's GEMM spends its time
// packing; this kernel keeps a block of kRowBlock neurons × a tile of samples in vector registers
// (Eigen's packet primitives, so it vectorises for SSE, AVX or AVX-512 alike), the weights packed
// by MlpEvaluator so that each step's kRowBlock broadcasts are adjacent. Each sample stays in its
// own SIMD lane: a NaN sample cannot spill into its neighbours.
//
// Where the time goes (mlp_bench, perf; model 2: 2620 multiply-adds and 100 tanh per evaluation):
// the multiply-add loop runs near the core's full rate; tanh (tanhRational: 2 multiplies, 8
// multiply-adds and a division per value) runs on the same FMA pipes, and its 100 cost about as
// much as 1 200 of the model's multiply-adds, which caps the kernel at about 68 % of the bound.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>

#include <Eigen/Core>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "mlp_kernel.hpp"

namespace edwa::mlp_kernel {
namespace {

namespace ei = Eigen::internal;
using Packet = ei::packet_traits<float>::type;
constexpr int kPacketSize = ei::packet_traits<float>::size;
// Register blocking: kRowBlock neurons × kTilePackets packets of samples are accumulated in
// registers (5 × 4 = 20 of AVX-512's 32 vector registers; 5 × 2 of AVX's or SSE's 16).
constexpr int kTilePackets = kPacketSize >= 16 ? 4 : (kPacketSize > 1 ? 2 : 8);
constexpr int kTile = kTilePackets * kPacketSize;  // samples per tile
static_assert(kRowBlock == 5, "denseLayer handles a remainder of up to 4 neurons");
static_assert(kTile <= kMaxTile, "the tile buffers hold kMaxTile samples");

// tanh(x) = x·P(x²)/Q(x²) on |x| ≤ 8.5 (clamped beyond, where tanh is 1 within 8e-8): a minimax
// rational of degrees 9/8, absolute error 6e-8 in exact arithmetic, 3.5e-7 evaluated in float32
// (Eigen 3.4's ptanh: 3.4e-7, degrees 13/6 and a select for |x| < 4e-4, which this one does not
// need: its error is absolute and P(0)/Q(0) = 1 within 1e-8). Fitted by iterated weighted least
// squares (Lawson) on [0, 8.5]; tanh is odd, so one side suffices. A NaN stays NaN: Eigen's
// pmin/pmax keep std::min's order, which returns a NaN first argument.
inline Packet tanhRational(const Packet& a) {
  const Packet x = ei::pmax(ei::pmin(a, ei::pset1<Packet>(8.5f)), ei::pset1<Packet>(-8.5f));
  const Packet x2 = ei::pmul(x, x);
  Packet p = ei::pmadd(x2, ei::pset1<Packet>(1.5351936549306385e-08f), ei::pset1<Packet>(2.200250899428827e-05f));
  p = ei::pmadd(x2, p, ei::pset1<Packet>(0.003578692173702963f));
  p = ei::pmadd(x2, p, ei::pset1<Packet>(0.13450587218785412f));
  p = ei::pmadd(x2, p, ei::pset1<Packet>(0.9999999913785649f));
  p = ei::pmul(x, p);
  Packet q = ei::pmadd(x2, ei::pset1<Packet>(8.578836237153491e-07f), ei::pset1<Packet>(0.00034225644939536303f));
  q = ei::pmadd(x2, q, ei::pset1<Packet>(0.026191816965884664f));
  q = ei::pmadd(x2, q, ei::pset1<Packet>(0.46783915425278055f));
  q = ei::pmadd(x2, q, ei::pset1<Packet>(1.0f));
  return ei::pdiv(p, q);
}

// out[o][s] = b[o] + Σ_i w[o][i] in[i][s] for R neurons (weights packed: step i's R weights at
// w + i·R) and the first S packets of samples of the tile.
template <int R, int S>
inline void neuronBlock(const float* w, const float* b, int n_in, const float* in, float* out) {
  Packet acc[R][S];
  for (int r = 0; r < R; ++r)
    for (int s = 0; s < S; ++s) acc[r][s] = ei::pset1<Packet>(b[r]);
  for (int i = 0; i < n_in; ++i) {
    Packet x[S];
    for (int s = 0; s < S; ++s) x[s] = ei::pload<Packet>(in + i * kTile + s * kPacketSize);
    for (int r = 0; r < R; ++r) {
      const Packet wv = ei::pset1<Packet>(w[i * R + r]);
      for (int s = 0; s < S; ++s) acc[r][s] = ei::pmadd(wv, x[s], acc[r][s]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int s = 0; s < S; ++s) ei::pstore(out + r * kTile + s * kPacketSize, acc[r][s]);
}

// tanh in place over `rows` rows of S packets: a separate pass, so that the accumulators above
// need no registers for tanh's constants and consecutive packets overlap in the pipeline.
template <int S>
inline void tanhRows(float* y, int rows) {
  for (int o = 0; o < rows; ++o)
    for (int s = 0; s < S; ++s) {
      float* p = y + o * kTile + s * kPacketSize;
      ei::pstore(p, tanhRational(ei::pload<Packet>(p)));
    }
}

template <int S>
void denseLayer(const float* w, const float* b, int n_in, int n_out, const float* in, float* out, bool act) {
  int o = 0;
  for (; o + kRowBlock <= n_out; o += kRowBlock)
    neuronBlock<kRowBlock, S>(w + o * n_in, b + o, n_in, in, out + o * kTile);
  // The remaining 0-4 neurons in one block: independent accumulators hide the FMA latency.
  const float *wo = w + o * n_in, *bo = b + o;
  float* oo = out + o * kTile;
  switch (n_out - o) {
    case 4: neuronBlock<4, S>(wo, bo, n_in, in, oo); break;
    case 3: neuronBlock<3, S>(wo, bo, n_in, in, oo); break;
    case 2: neuronBlock<2, S>(wo, bo, n_in, in, oo); break;
    case 1: neuronBlock<1, S>(wo, bo, n_in, in, oo); break;
    default: break;
  }
  if (act) tanhRows<S>(out, n_out);
}

// All layers over the tile in a.tile_a; returns the buffer holding the output layer's result.
template <int S>
float* runTile(const Args& a) {
  float* x = a.tile_a;
  float* y = a.tile_b;
  int width = a.n_in;
  for (int l = 0; l < a.n_layers; ++l) {
    denseLayer<S>(a.weights[l], a.biases[l], width, a.rows[l], x, y, l + 1 < a.n_layers);
    std::swap(x, y);
    width = a.rows[l];
  }
  return x;
}

#if defined(__AVX512F__)
// The inputs of 16 consecutive samples stored densely (in_stride = n_in ≤ 16: n_in registers of
// 16 floats), transposed in registers: feature i of sample s, at s·n_in + i, goes to lane s of
// packet i. Each packet takes one two-register permute per pair of loaded registers (the index's
// low 5 bits pick within the pair), kept where that pair holds the lane's source. AVX-512's
// gather does the same 16 loads one by one, about 10 times slower here (mlp_bench, perf).
class DenseTransposer {
 public:
  explicit DenseTransposer(int n_in) : n_in_(n_in), pairs_((n_in + 1) / 2) {
    const __m512i base = _mm512_mullo_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                                            _mm512_set1_epi32(n_in));
    for (int i = 0; i < n_in; ++i) {
      idx_[i] = _mm512_add_epi32(base, _mm512_set1_epi32(i));
      const __m512i pair = _mm512_srli_epi32(idx_[i], 5);
      for (int p = 0; p < pairs_; ++p) mask_[i][p] = _mm512_cmpeq_epi32_mask(pair, _mm512_set1_epi32(p));
    }
  }
  static bool applies(int n_in, std::ptrdiff_t in_stride) { return n_in <= 16 && in_stride == n_in; }
  // 16 samples from `src` (16·n_in floats) into x[i·kTile + lane].
  void packet(const float* src, float* x) const {
    __m512 r[16];
    for (int k = 0; k < n_in_; ++k) r[k] = _mm512_loadu_ps(src + 16 * k);
    if (n_in_ % 2) r[n_in_] = r[n_in_ - 1];  // the odd register's pair partner, never selected
    for (int i = 0; i < n_in_; ++i) {
      __m512 out = _mm512_setzero_ps();
      for (int p = 0; p < pairs_; ++p)
        out = _mm512_mask_mov_ps(out, mask_[i][p], _mm512_permutex2var_ps(r[2 * p], idx_[i], r[2 * p + 1]));
      _mm512_store_ps(x + i * kTile, out);
    }
  }

 private:
  int n_in_, pairs_;
  __m512i idx_[16];
  __mmask16 mask_[16][8];
};
#endif

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

double EDWA_MLP_KERNEL_FMA(long iterations) {
  // kChains independent chains of packet multiply-adds, so that latency does not count: a core
  // with two FMA pipes of latency 4 (Zen 4/5, Skylake-X) needs 8 in flight, SSE2's multiply then
  // add about 12. All chains and the two constants stay in registers: 16 chains with AVX-512's 32
  // vector registers, 12 with the 16 of AVX2 and SSE (more would spill to the stack, and the bound
  // would be the store-to-load latency). Timed in this thread's CPU time like mlp_bench's kernel
  // figures, so that another process sharing the core does not lower the bound.
  constexpr int kChains = kPacketSize >= 16 ? 16 : 12;
  const Packet m = ei::pset1<Packet>(0.999f), c = ei::pset1<Packet>(1e-3f);
  Packet y[kChains];
  for (int j = 0; j < kChains; ++j) y[j] = ei::pset1<Packet>(0.1f * static_cast<float>(j));
  const double t0 = threadCpuSeconds();
  for (long k = 0; k < iterations; ++k) {
#pragma GCC unroll 16
    for (int j = 0; j < kChains; ++j) y[j] = ei::pmadd(y[j], m, c);
  }
  const double elapsed = threadCpuSeconds() - t0;
  Packet sum = y[0];
  for (int j = 1; j < kChains; ++j) sum = ei::padd(sum, y[j]);
  volatile float keep = ei::predux(sum);  // keeps the loop
  (void)keep;
  return kChains * kPacketSize * static_cast<double>(iterations) / elapsed;
}

double EDWA_MLP_KERNEL_TANH(long iterations) {
  // The kernel's own pass (tanhRows) over a tile of 40 neurons, in place, in L1: values per
  // second of this thread's CPU time. Values stay in tanh's range, so every pass does the same work.
  alignas(kAlignBytes) float y[40 * kTile];
  for (int k = 0; k < 40 * kTile; ++k) y[k] = 0.05f * static_cast<float>(k % 97) - 2.4f;
  const double t0 = threadCpuSeconds();
  for (long k = 0; k < iterations; ++k) {
    tanhRows<kTilePackets>(y, 40);
    asm volatile("" : : "r"(y) : "memory");  // each pass reads the previous one's results
  }
  const double elapsed = threadCpuSeconds() - t0;
  volatile float keep = y[7];
  (void)keep;
  return 40.0 * kTile * static_cast<double>(iterations) / elapsed;
}

int EDWA_MLP_KERNEL_RUN(const Args& a) {
  int invalid = 0;
  alignas(kAlignBytes) float probe[kMaxTile];
#if defined(__AVX512F__)
  std::optional<DenseTransposer> transposer;  // on the stack: no allocation
  if (kPacketSize == 16 && DenseTransposer::applies(a.n_in, a.in_stride)) transposer.emplace(a.n_in);
#endif
  for (std::ptrdiff_t c0 = 0; c0 < a.n; c0 += kTile) {
    const int count = static_cast<int>(std::min<std::ptrdiff_t>(kTile, a.n - c0));
    const int packets = (count + kPacketSize - 1) / kPacketSize;
    // Gather the tile feature-major (copies only): whole packets with strided loads (AVX2 and
    // AVX-512 gathers; dense inputs with AVX-512 transposed in registers instead), the last
    // partial packet sample by sample, its lanes past the batch's end 0.
    float* x = a.tile_a;
    const int whole = count / kPacketSize;
    const float* first = a.in + c0 * a.in_stride;
#if defined(__AVX512F__)
    if (transposer)
      for (int s = 0; s < whole; ++s) transposer->packet(first + s * kPacketSize * a.in_stride, x + s * kPacketSize);
    else
#endif
    for (int s = 0; s < whole; ++s)
      for (int i = 0; i < a.n_in; ++i)
        ei::pstore(x + i * kTile + s * kPacketSize,
                   ei::pgather<float, Packet>(first + s * kPacketSize * a.in_stride + i, static_cast<Eigen::Index>(a.in_stride)));
    for (int s = whole * kPacketSize; s < packets * kPacketSize; ++s)
      for (int i = 0; i < a.n_in; ++i) x[i * kTile + s] = s < count ? first[s * a.in_stride + i] : 0.0f;
    // Standardise as training did, (x − mean)/std (here times 1/std: within an ulp), packet by
    // packet. `pr` turns NaN in the lane of a sample with any non-finite value (inf·0, NaN·0).
    const Packet zero = ei::pzero(Packet());
    for (int s = 0; s < packets; ++s) {
      Packet pr = zero;
      for (int i = 0; i < a.n_in; ++i) {
        float* p = x + i * kTile + s * kPacketSize;
        const Packet z = ei::pmul(ei::psub(ei::pload<Packet>(p), ei::pset1<Packet>(a.in_mean[i])),
                                  ei::pset1<Packet>(a.in_scale[i]));
        pr = ei::padd(pr, ei::pmul(z, zero));
        ei::pstore(p, z);
      }
      ei::pstore(probe + s * kPacketSize, pr);
    }
    // Short tiles (small batches, the last tile) run a narrower kernel: fewer wasted lanes.
    float* y = packets <= 1                   ? runTile<1>(a)
               : packets <= kTilePackets / 2 ? runTile<kTilePackets / 2>(a)
                                              : runTile<kTilePackets>(a);
    // Undo the output standardisation, y·std + mean, and probe the outputs for non-finite values.
    // A whole packet whose lanes are all finite (the sum of the probe's lanes is not NaN) is
    // scattered to its columns at once; any other sample by sample.
    for (int s = 0; s < packets; ++s) {
      Packet pr = ei::pload<Packet>(probe + s * kPacketSize);
      for (int o = 0; o < a.n_out; ++o) {
        float* p = y + o * kTile + s * kPacketSize;
        const Packet v = ei::pmadd(ei::pload<Packet>(p), ei::pset1<Packet>(a.out_std[o]), ei::pset1<Packet>(a.out_mean[o]));
        pr = ei::padd(pr, ei::pmul(v, zero));
        ei::pstore(p, v);
      }
      const float all = ei::predux(pr);
      const std::ptrdiff_t c = c0 + s * kPacketSize;
      if (s < whole && all == all) {
        for (int o = 0; o < a.n_out; ++o)
          ei::pscatter<float, Packet>(a.out + c * a.out_stride + o, ei::pload<Packet>(y + o * kTile + s * kPacketSize),
                                      static_cast<Eigen::Index>(a.out_stride));
        std::fill_n(a.valid + c, kPacketSize, std::uint8_t{1});
        continue;
      }
      ei::pstore(probe + s * kPacketSize, pr);
      for (int l = 0; l < kPacketSize && s * kPacketSize + l < count; ++l) {
        const int k = s * kPacketSize + l;
        const bool ok = probe[k] == probe[k];
        float* column = a.out + (c0 + k) * a.out_stride;
        for (int o = 0; o < a.n_out; ++o) column[o] = ok ? y[o * kTile + k] : 0.0f;
        invalid += ok ? 0 : 1;
        a.valid[c0 + k] = ok ? 1 : 0;
      }
    }
  }
  return invalid;
}

}  // namespace edwa::mlp_kernel
