// GCC 12 reports "'__Y' is used uninitialized" inside its own AVX-512 intrinsics when Eigen's
// vectorised tanh is inlined here (a known false positive of avx512fintrin.h); silence it for this
// file only. The pragmas must come before the first Eigen include to cover the inlined code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {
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

}  // namespace

MlpEvaluator::MlpEvaluator(const MlpModel& model, Eigen::Index max_batch)
    : n_in_(model.inputCount()), n_out_(model.outputCount()), max_batch_(max_batch) {
  if (max_batch < 1) throw InvalidInput("max_batch", std::to_string(max_batch), "at least 1 sample");
  Eigen::Index widest = std::max(n_in_, n_out_);
  for (const MlpLayer& l : model.layers()) {
    layers_.push_back({l.weights, l.biases});
    widest = std::max(widest, l.weights.rows());
  }
  in_mean_ = model.inputMean();
  in_scale_ = model.inputStd().cwiseInverse();
  out_mean_ = model.outputMean();
  out_std_ = model.outputStd();
  tile_a_ = Eigen::VectorXf::Zero(widest * kTile);
  tile_b_ = Eigen::VectorXf::Zero(widest * kTile);
  tile_ok_.setZero(kTile);
  inputs_ = Eigen::MatrixXf::Zero(n_in_, max_batch);
  outputs_ = Eigen::MatrixXf::Zero(n_out_, max_batch);
  valid_ = ValidityFlags::Zero(max_batch);
}

int MlpEvaluator::evaluate(Eigen::Index n) {
  if (n < 0 || n > max_batch_)
    throw std::invalid_argument("MlpEvaluator::evaluate: batch of " + std::to_string(n) +
                                " samples: expected 0.." + std::to_string(max_batch_) + " (the maximum batch)");
  return evaluate(inputs_.leftCols(n), outputs_.leftCols(n), valid_.head(n));
}

int MlpEvaluator::evaluate(const Eigen::Ref<const Eigen::MatrixXf>& in, Eigen::Ref<Eigen::MatrixXf> out,
                           Eigen::Ref<ValidityFlags> valid) {
  const Eigen::Index n = in.cols();
  if (in.rows() != n_in_)
    throw std::invalid_argument("MlpEvaluator::evaluate: inputs have " + std::to_string(in.rows()) +
                                " features (rows): expected " + std::to_string(n_in_) + " (the model's inputs)");
  if (n > max_batch_)
    throw std::invalid_argument("MlpEvaluator::evaluate: batch of " + std::to_string(n) +
                                " samples: expected at most " + std::to_string(max_batch_) + " (the maximum batch)");
  if (out.rows() != n_out_ || out.cols() < n || valid.size() < n)
    throw std::invalid_argument("MlpEvaluator::evaluate: output " + std::to_string(out.rows()) + " × " +
                                std::to_string(out.cols()) + ", validity " + std::to_string(valid.size()) +
                                ": expected " + std::to_string(n_out_) + " × " + std::to_string(n) + " and " +
                                std::to_string(n));
  int invalid = 0;
  for (Eigen::Index c0 = 0; c0 < n; c0 += kTile) {
    const int count = static_cast<int>(std::min<Eigen::Index>(kTile, n - c0));
    // Gather the tile feature-major and standardise it as training did, (x − mean)/std (here times
    // 1/std: within an ulp). `probe` turns NaN for a sample with any non-finite value (inf·0, NaN·0).
    float* x = tile_a_.data();
    for (int s = 0; s < count; ++s) {
      const float* column = in.data() + (c0 + s) * in.outerStride();
      float probe = 0.0f;
      for (int i = 0; i < n_in_; ++i) {
        const float z = (column[i] - in_mean_[i]) * in_scale_[i];
        probe += z * 0.0f;
        x[i * kTile + s] = z;
      }
      tile_ok_[s] = probe == probe;
    }
    const int packets = (count + kPacketSize - 1) / kPacketSize;
    for (int s = count; s < packets * kPacketSize; ++s)
      for (int i = 0; i < n_in_; ++i) x[i * kTile + s] = 0.0f;
    // Short tiles (small batches, the last tile) run a narrower kernel: fewer wasted lanes.
    if (packets <= 1) evaluateTile<1>();
    else if (packets <= kTilePackets / 2) evaluateTile<kTilePackets / 2>();
    else evaluateTile<kTilePackets>();
    // The output layer's result is in tile_a_ or tile_b_, whichever the last layer wrote.
    const float* y = (layers_.size() % 2 == 1 ? tile_b_ : tile_a_).data();
    for (int s = 0; s < count; ++s) {
      bool ok = tile_ok_[s] != 0;
      for (int o = 0; o < n_out_; ++o) {
        const float v = y[o * kTile + s] * out_std_[o] + out_mean_[o];
        ok = ok && std::isfinite(v);
        out(o, c0 + s) = v;
      }
      if (!ok) {
        out.col(c0 + s).setZero();
        ++invalid;
      }
      valid[c0 + s] = ok ? 1 : 0;
    }
  }
  return invalid;
}

template <int S>
void MlpEvaluator::evaluateTile() {
  float* a = tile_a_.data();
  float* b = tile_b_.data();
  int width = n_in_;
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const int rows = static_cast<int>(layer.weights.rows());
    if (l + 1 < layers_.size())
      denseLayer<S, true>(layer.weights.data(), layer.biases.data(), width, rows, a, b);
    else
      denseLayer<S, false>(layer.weights.data(), layer.biases.data(), width, rows, a, b);
    std::swap(a, b);
    width = rows;
  }
}

}  // namespace edwa
