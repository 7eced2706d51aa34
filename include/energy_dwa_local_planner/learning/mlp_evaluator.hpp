// MlpEvaluator: batched, allocation-free evaluation of an MlpModel on float32 (DESIGN.md §6).
//
// Inputs and outputs are column-per-sample matrices (features × samples), so one call scores all
// samples of all candidate trajectories. All buffers are sized at construction; evaluate()
// allocates nothing and never throws for data: a sample whose input or output is not finite is
// flagged invalid (0) and its outputs are set to 0, so the caller falls back for that sample
// (e.g. to the analytic inverse dynamics of kinetic_model.hpp).
//
// The kernel (src/learning/mlp_kernel_impl.hpp) keeps a block of neurons × a tile of samples in
// vector registers with Eigen's packet primitives, and evaluates tanh as a vectorised rational
// function (absolute error 6e-8, 3.5e-7 in float32). It is compiled for the build's target
// (`generic`: SSE2 on x86-64 unless EDWA_NATIVE_ARCH) and, on x86-64, also for AVX2 + FMA (`avx2`)
// and AVX-512 (`avx512`); the widest one this CPU runs is chosen when the evaluator is built
// (EDWA_MLP_KERNEL=generic|avx2|avx512 in the environment, or useKernel(), picks another). All
// give the same outputs within float rounding (test_mlp_evaluator checks each against a double
// reference).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {

namespace mlp_kernel {
struct Args;  // src/learning/mlp_kernel.hpp
}

using ValidityFlags = Eigen::Array<std::uint8_t, Eigen::Dynamic, 1>;  // 1 valid, 0 invalid

enum class MlpKernel { kGeneric, kAvx2, kAvx512 };
const char* toString(MlpKernel k);
// The kernels this binary has and this CPU can run, narrowest first (kGeneric always).
std::vector<MlpKernel> availableMlpKernels();
// The widest of them, or the one $EDWA_MLP_KERNEL names (InvalidInput if it is not available).
MlpKernel defaultMlpKernel();
// Floats per vector of a kernel (generic: the build target's, e.g. 4 for SSE2).
int mlpKernelWidth(MlpKernel k);
// Floats this core multiply-adds per second of the calling thread's CPU time with kernel k's
// vectors (16 or 12 independent chains over `iterations` rounds): the bound the kernel's arithmetic puts
// on it (mlp_bench).
double mlpKernelMultiplyAddRate(MlpKernel k, long iterations = 20000000);
// tanh values per second of CPU time of kernel k's activation pass (mlp_bench: where the time
// beyond the multiply-add bound goes).
double mlpKernelTanhRate(MlpKernel k, long iterations = 20000);

class MlpEvaluator {
 public:
  // Copies the model's weights into the kernel's layout and sizes every buffer for `max_batch`
  // samples per call. Throws InvalidInput when max_batch < 1.
  MlpEvaluator(const MlpModel& model, Eigen::Index max_batch);

  // The kernel evaluate() runs (defaultMlpKernel() at construction); useKernel throws
  // InvalidInput for one this CPU cannot run.
  MlpKernel kernel() const { return kernel_; }
  void useKernel(MlpKernel k);

  int inputCount() const { return n_in_; }
  int outputCount() const { return n_out_; }
  Eigen::Index maxBatch() const { return max_batch_; }

  // Evaluates in.cols() samples (in: inputCount() × n, column per sample, in the model's input
  // order; see MlpModel::requireInputs). Writes out.leftCols(n) and valid.head(n); returns the
  // number of invalid samples. Shapes are the caller's contract: a wrong feature count or a batch
  // above maxBatch() throws std::invalid_argument (a programming error, found on the first call).
  int evaluate(const Eigen::Ref<const Eigen::MatrixXf>& in, Eigen::Ref<Eigen::MatrixXf> out,
               Eigen::Ref<ValidityFlags> valid);

  // The same on the evaluator's own buffers: fill inputs().leftCols(n), call evaluate(n), read
  // outputs() and valid().
  Eigen::MatrixXf& inputs() { return inputs_; }
  const Eigen::MatrixXf& outputs() const { return outputs_; }
  const ValidityFlags& valid() const { return valid_; }
  int evaluate(Eigen::Index n);

 private:
  struct Layer {
    Eigen::VectorXf weights;  // out × in, packed by blocks of neurons (mlp_kernel.hpp, Args::weights)
    Eigen::VectorXf biases;
  };
  struct AlignedFree {
    void operator()(float* p) const;
  };

  int n_in_ = 0;
  int n_out_ = 0;
  Eigen::Index max_batch_ = 0;
  MlpKernel kernel_ = MlpKernel::kGeneric;
  int (*run_)(const mlp_kernel::Args&) = nullptr;
  std::vector<Layer> layers_;
  std::vector<const float*> weight_ptrs_, bias_ptrs_;
  std::vector<int> rows_;
  Eigen::VectorXf in_mean_, in_scale_, out_mean_, out_std_;  // in_scale_ = 1 / input std
  // One tile of samples, feature-major (feature i of sample s at i·tile + s), ping-pong; aligned
  // for the widest kernel.
  std::unique_ptr<float, AlignedFree> tile_a_, tile_b_;
  Eigen::Array<std::uint8_t, Eigen::Dynamic, 1> tile_ok_;
  Eigen::MatrixXf inputs_, outputs_;
  ValidityFlags valid_;
};

}  // namespace edwa
