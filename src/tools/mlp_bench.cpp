// mlp_bench: single-thread throughput of batched MLP inference (MlpEvaluator), in evaluations
// (samples) per second at batch sizes 1, 100 and 10 000, and what that means for one planning
// cycle of 800 trajectories × 34 steps (27 200 samples in one batch). Every MLP kernel this CPU
// runs is measured (generic: the build's target; avx2, avx512: chosen at run time, the default
// is the widest), with the bound its vectors' multiply-add rate puts on it.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace {

void usage() {
  std::cout << "usage: mlp_bench [--model FILE] [--seconds S] [--batches LIST] [--kernels LIST]\n"
               "  --model    model file (default: the package's models/model2_extended.json)\n"
               "  --seconds  measuring time per batch size, split in 5 runs (default 2.0)\n"
               "  --batches  comma-separated batch sizes (default 1,100,10000,27200)\n"
               "  --kernels  comma-separated MLP kernels to measure (default: every one this CPU runs)\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = edwa::defaultModelPath("model2_extended.json");
  double seconds = 2.0;
  std::vector<long> batches = {1, 100, 10000, 27200};
  std::vector<edwa::MlpKernel> kernels;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") { usage(); return 0; }
    if (i + 1 >= argc) { std::cerr << "mlp_bench: " << arg << " needs a value\n"; return 2; }
    const std::string value = argv[++i];
    if (arg == "--model") path = value;
    else if (arg == "--seconds") seconds = std::atof(value.c_str());
    else if (arg == "--kernels") {
      for (std::size_t s = 0; s < value.size();) {
        const std::size_t e = std::min(value.find(',', s), value.size());
        const std::string name = value.substr(s, e - s);
        bool found = false;
        for (edwa::MlpKernel k : edwa::availableMlpKernels())
          if (name == edwa::toString(k)) kernels.push_back(k), found = true;
        if (!found) { std::cerr << "mlp_bench: --kernels: '" << name << "' is not a kernel this CPU runs\n"; return 2; }
        s = e + 1;
      }
    }
    else if (arg == "--batches") {
      batches.clear();
      for (std::size_t s = 0; s < value.size();) {
        const std::size_t e = std::min(value.find(',', s), value.size());
        batches.push_back(std::atol(value.substr(s, e - s).c_str()));
        s = e + 1;
      }
    } else { std::cerr << "mlp_bench: unknown argument " << arg << "\n"; usage(); return 2; }
  }
  try {
    const edwa::MlpModel model = edwa::MlpModel::load(path);
    std::string sizes = std::to_string(model.inputCount());
    for (const edwa::MlpLayer& l : model.layers()) sizes += "-" + std::to_string(l.weights.rows());
    if (kernels.empty()) kernels = edwa::availableMlpKernels();
    std::string available;
    for (edwa::MlpKernel k : edwa::availableMlpKernels()) available += std::string(available.empty() ? "" : ", ") + edwa::toString(k);
    std::printf("mlp_bench: %s (%s, layers %s), one thread\n", model.name().c_str(), path.c_str(), sizes.c_str());
    std::printf("MLP kernels this CPU runs: %s; the planner uses %s (the widest, or $EDWA_MLP_KERNEL); the rest of the "
                "build is compiled for Eigen SIMD %s\n",
                available.c_str(), edwa::toString(edwa::defaultMlpKernel()), Eigen::SimdInstructionSetsInUse());
    const long max_batch = *std::max_element(batches.begin(), batches.end());
    edwa::MlpEvaluator eval(model, max_batch);
    // Inputs spread like the training data: mean ± 1.5 std of each feature.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f);
    for (long c = 0; c < max_batch; ++c)
      for (int i = 0; i < model.inputCount(); ++i)
        eval.inputs()(i, c) = model.inputMean()[i] + u(rng) * model.inputStd()[i];
    long macs = 0;
    for (const edwa::MlpLayer& l : model.layers()) macs += l.weights.size();
    const double cycle = 800.0 * 34.0;
    for (const edwa::MlpKernel kernel : kernels) {
      eval.useKernel(kernel);
      const char* name = edwa::toString(kernel);
      // The machine may be shared: each figure is the best of 5 runs of seconds/5 (the median too).
      double at_10000 = 0.0, at_cycle = 0.0;
      for (const long batch : batches) {
        eval.evaluate(batch);  // warm-up
        std::vector<double> rates;
        for (int run = 0; run < 5; ++run) {
          long calls = 0;
          const auto t0 = std::chrono::steady_clock::now();
          double elapsed = 0.0;
          do {
            for (int k = 0; k < 8; ++k) eval.evaluate(batch);
            calls += 8;
            elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          } while (elapsed < seconds / 5);
          rates.push_back(static_cast<double>(calls) * batch / elapsed);
        }
        std::sort(rates.begin(), rates.end());
        const double best = rates.back(), median = rates[2];
        if (batch == 10000) at_10000 = best;
        if (batch == 27200) at_cycle = best;
        std::printf("[%s] batch %6ld: %8.2f M evaluations/s best of 5 (median %6.2f; %6.1f ns per evaluation, %9.2f us per call)\n",
                    name, batch, best / 1e6, median / 1e6, 1e9 / best, 1e6 * batch / best);
      }
      // What this core allows at best with these vectors: one evaluation's multiply-adds at the
      // measured rate (the tanh evaluations and the data movement come on top, on the same ports).
      const double rate = edwa::mlpKernelMultiplyAddRate(kernel);
      std::printf("[%s] this core: %.1f G float multiply-adds/s (%d lanes); one evaluation = %ld multiply-adds: the "
                  "multiply-adds alone allow at most %.1f M evaluations/s (the kernel reaches %.0f %% of that)\n",
                  name, rate / 1e9, edwa::mlpKernelWidth(kernel), macs, rate / macs / 1e6,
                  at_10000 > 0 ? 100.0 * at_10000 * macs / rate : 0.0);
      if (at_10000 > 0)
        std::printf("[%s] target 20 M evaluations/s at batch 10000: %s (%.2f M/s)\n", name,
                    at_10000 >= 20e6 ? "reached" : "NOT reached", at_10000 / 1e6);
      if (at_cycle > 0)
        std::printf("[%s] planning cycle of 800 trajectories x 34 steps = %.0f evaluations in one batch: %.2f ms (target < 2 ms: %s)\n",
                    name, cycle, 1e3 * cycle / at_cycle, cycle / at_cycle < 2e-3 ? "reached" : "NOT reached");
    }
    // For comparison: the same network through Eigen's matrix products (GEMM) and Eigen's tanh on a
    // 10 000-sample batch (the build's SIMD; allocating temporaries, which the evaluator avoids).
    {
      const long n = std::min<long>(10000, max_batch);
      const Eigen::MatrixXf x = eval.inputs().leftCols(n);
      Eigen::MatrixXf h;
      double best = 0.0;
      for (int run = 0; run < 5; ++run) {
        long calls = 0;
        const auto t0 = std::chrono::steady_clock::now();
        double elapsed = 0.0;
        do {
          h = (x.colwise() - model.inputMean()).array().colwise() * model.inputStd().cwiseInverse().array();
          for (std::size_t l = 0; l < model.layers().size(); ++l) {
            h = (model.layers()[l].weights * h).colwise() + model.layers()[l].biases;
            if (l + 1 < model.layers().size()) h = h.array().tanh().matrix();
          }
          ++calls;
          elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        } while (elapsed < seconds / 5);
        best = std::max(best, static_cast<double>(calls) * n / elapsed);
      }
      std::printf("reference, Eigen GEMM + tanh (%s) at batch %ld: %.2f M evaluations/s best of 5\n",
                  Eigen::SimdInstructionSetsInUse(), n, best / 1e6);
    }
  } catch (const std::exception& err) {
    std::cerr << "mlp_bench: " << err.what() << "\n";
    return 1;
  }
  return 0;
}
