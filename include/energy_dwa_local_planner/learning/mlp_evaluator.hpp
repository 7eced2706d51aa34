// MlpEvaluator: batched, allocation-free evaluation of an MlpModel on float32 (DESIGN.md §6).
//
// Inputs and outputs are column-per-sample matrices (features × samples), so one call scores all
// samples of all candidate trajectories. All buffers are sized at construction; evaluate()
// allocates nothing and never throws for data: a sample whose input or output is not finite is
// flagged invalid (0) and its outputs are set to 0, so the caller falls back for that sample
// (e.g. to the analytic inverse dynamics of kinetic_model.hpp).
//
// Why not Eigen's matrix product: with layers of 20-40 neurons, Eigen's GEMM spends its time
// packing (≈7 M evaluations/s here); this kernel keeps a tile of samples in vector registers
// (Eigen's packet primitives, so it vectorises for SSE, AVX or AVX-512 alike) and applies Eigen's
// vectorised tanh in place (≈2× faster). Each sample stays in its own SIMD lane: a NaN sample
// cannot spill into its neighbours.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {

using ValidityFlags = Eigen::Array<std::uint8_t, Eigen::Dynamic, 1>;  // 1 valid, 0 invalid

class MlpEvaluator {
 public:
  // Copies the model's weights into the kernel's layout and sizes every buffer for `max_batch`
  // samples per call. Throws InvalidInput when max_batch < 1.
  MlpEvaluator(const MlpModel& model, Eigen::Index max_batch);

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
  using RowMajorXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Layer {
    RowMajorXf weights;  // out × in, rows contiguous for the kernel's broadcasts
    Eigen::VectorXf biases;
  };
  template <int S>
  void evaluateTile();

  int n_in_ = 0;
  int n_out_ = 0;
  Eigen::Index max_batch_ = 0;
  std::vector<Layer> layers_;
  Eigen::VectorXf in_mean_, in_scale_, out_mean_, out_std_;  // in_scale_ = 1 / input std
  // One tile of samples, feature-major (feature i of sample s at i·kTile + s), ping-pong.
  Eigen::VectorXf tile_a_, tile_b_;
  Eigen::Array<std::uint8_t, Eigen::Dynamic, 1> tile_ok_;
  Eigen::MatrixXf inputs_, outputs_;
  ValidityFlags valid_;
};

}  // namespace edwa
