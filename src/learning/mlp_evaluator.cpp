#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "mlp_kernel.hpp"

namespace edwa {

const char* toString(MlpKernel k) {
  switch (k) {
    case MlpKernel::kGeneric: return "generic";
    case MlpKernel::kAvx2: return "avx2";
    case MlpKernel::kAvx512: return "avx512";
  }
  return "?";
}

std::vector<MlpKernel> availableMlpKernels() {
  std::vector<MlpKernel> out = {MlpKernel::kGeneric};
#ifdef EDWA_MLP_KERNEL_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v3")) out.push_back(MlpKernel::kAvx2);
  if (__builtin_cpu_supports("x86-64-v4")) out.push_back(MlpKernel::kAvx512);
#endif
  return out;
}

MlpKernel defaultMlpKernel() {
  const std::vector<MlpKernel> kernels = availableMlpKernels();
  const char* env = std::getenv("EDWA_MLP_KERNEL");
  if (!env || !*env) return kernels.back();
  std::string names;
  for (MlpKernel k : kernels) {
    if (toString(k) == std::string(env)) return k;
    names += (names.empty() ? "" : ", ") + std::string(toString(k));
  }
  throw InvalidInput("EDWA_MLP_KERNEL", std::string("'") + env + "'", "one this CPU runs: " + names);
}

int mlpKernelWidth(MlpKernel k) {
  switch (k) {
    case MlpKernel::kGeneric: return mlp_kernel::genericWidth();
    case MlpKernel::kAvx2: return 8;
    case MlpKernel::kAvx512: return 16;
  }
  return 0;
}

double mlpKernelMultiplyAddRate(MlpKernel k, long iterations) {
  const std::vector<MlpKernel> kernels = availableMlpKernels();
  if (std::find(kernels.begin(), kernels.end(), k) == kernels.end())
    throw InvalidInput("MLP kernel", toString(k), "one this CPU runs");
  switch (k) {
#ifdef EDWA_MLP_KERNEL_X86
    case MlpKernel::kAvx2: return mlp_kernel::multiplyAddRateAvx2(iterations);
    case MlpKernel::kAvx512: return mlp_kernel::multiplyAddRateAvx512(iterations);
#endif
    default: return mlp_kernel::multiplyAddRateGeneric(iterations);
  }
}

double mlpKernelTanhRate(MlpKernel k, long iterations) {
  const std::vector<MlpKernel> kernels = availableMlpKernels();
  if (std::find(kernels.begin(), kernels.end(), k) == kernels.end())
    throw InvalidInput("MLP kernel", toString(k), "one this CPU runs");
  switch (k) {
#ifdef EDWA_MLP_KERNEL_X86
    case MlpKernel::kAvx2: return mlp_kernel::tanhRateAvx2(iterations);
    case MlpKernel::kAvx512: return mlp_kernel::tanhRateAvx512(iterations);
#endif
    default: return mlp_kernel::tanhRateGeneric(iterations);
  }
}

void MlpEvaluator::AlignedFree::operator()(float* p) const { std::free(p); }

MlpEvaluator::MlpEvaluator(const MlpModel& model, Eigen::Index max_batch)
    : n_in_(model.inputCount()), n_out_(model.outputCount()), max_batch_(max_batch) {
  if (max_batch < 1) throw InvalidInput("max_batch", std::to_string(max_batch), "at least 1 sample");
  Eigen::Index widest = std::max(n_in_, n_out_);
  for (const MlpLayer& l : model.layers()) {
    // The kernel's layout (mlp_kernel.hpp, Args::weights): blocks of kRowBlock neurons, each
    // input's weights of the block side by side.
    const Eigen::Index rows = l.weights.rows(), cols = l.weights.cols();
    Eigen::VectorXf packed(rows * cols);
    for (Eigen::Index o = 0; o < rows; o += mlp_kernel::kRowBlock) {
      const Eigen::Index block = std::min<Eigen::Index>(mlp_kernel::kRowBlock, rows - o);
      for (Eigen::Index i = 0; i < cols; ++i)
        for (Eigen::Index r = 0; r < block; ++r) packed[o * cols + i * block + r] = l.weights(o + r, i);
    }
    layers_.push_back({std::move(packed), l.biases});
    widest = std::max(widest, rows);
  }
  for (const Layer& l : layers_) {
    weight_ptrs_.push_back(l.weights.data());
    bias_ptrs_.push_back(l.biases.data());
    rows_.push_back(static_cast<int>(l.biases.size()));
  }
  in_mean_ = model.inputMean();
  in_scale_ = model.inputStd().cwiseInverse();
  out_mean_ = model.outputMean();
  out_std_ = model.outputStd();
  // Sized (a multiple of the alignment) for the widest kernel's tile.
  const std::size_t bytes = ((widest * mlp_kernel::kMaxTile * sizeof(float) + mlp_kernel::kAlignBytes - 1) /
                             mlp_kernel::kAlignBytes) * mlp_kernel::kAlignBytes;
  for (auto* tile : {&tile_a_, &tile_b_}) {
    tile->reset(static_cast<float*>(std::aligned_alloc(mlp_kernel::kAlignBytes, bytes)));
    if (!*tile) throw std::bad_alloc();
    std::fill_n(tile->get(), bytes / sizeof(float), 0.0f);
  }
  tile_ok_.setZero(mlp_kernel::kMaxTile);
  inputs_ = Eigen::MatrixXf::Zero(n_in_, max_batch);
  outputs_ = Eigen::MatrixXf::Zero(n_out_, max_batch);
  valid_ = ValidityFlags::Zero(max_batch);
  useKernel(defaultMlpKernel());
}

void MlpEvaluator::useKernel(MlpKernel k) {
  const std::vector<MlpKernel> kernels = availableMlpKernels();
  if (std::find(kernels.begin(), kernels.end(), k) == kernels.end())
    throw InvalidInput("MLP kernel", toString(k), "one this CPU runs");
  kernel_ = k;
  switch (k) {
#ifdef EDWA_MLP_KERNEL_X86
    case MlpKernel::kAvx2: run_ = &mlp_kernel::runAvx2; break;
    case MlpKernel::kAvx512: run_ = &mlp_kernel::runAvx512; break;
#endif
    default: run_ = &mlp_kernel::runGeneric; break;
  }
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
  mlp_kernel::Args a;
  a.n_in = n_in_;
  a.n_out = n_out_;
  a.n_layers = static_cast<int>(layers_.size());
  a.weights = weight_ptrs_.data();
  a.biases = bias_ptrs_.data();
  a.rows = rows_.data();
  a.in_mean = in_mean_.data();
  a.in_scale = in_scale_.data();
  a.out_mean = out_mean_.data();
  a.out_std = out_std_.data();
  a.tile_a = tile_a_.get();
  a.tile_b = tile_b_.get();
  a.tile_ok = tile_ok_.data();
  a.in = in.data();
  a.in_stride = in.outerStride();
  a.n = n;
  a.out = out.data();
  a.out_stride = out.outerStride();
  a.valid = valid.data();
  return run_(a);
}

}  // namespace edwa
