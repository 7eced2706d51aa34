// mlp_bench: single-thread throughput of batched MLP inference (MlpEvaluator), in evaluations
// (samples) per second at batch sizes 1, 100 and 10 000, and what that means for one planning
// cycle of 800 trajectories × 34 steps (27 200 samples in one batch).
// GCC 12's false "'__Y' is used uninitialized" in avx512fintrin.h when Eigen's vectorised tanh is
// inlined (see src/learning/mlp_evaluator.cpp); before the first Eigen include.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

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
  std::cout << "usage: mlp_bench [--model FILE] [--seconds S] [--batches LIST]\n"
               "  --model    model file (default: the package's models/model2_extended.json)\n"
               "  --seconds  measuring time per batch size, split in 5 runs (default 2.0)\n"
               "  --batches  comma-separated batch sizes (default 1,100,10000,27200)\n";
}

// This core's multiply-add throughput in packet operations per second, on 12 independent packets
// so that latency does not count (Eigen's packets: the kernel's vector width).
double multiplyAddRate() {
  namespace ei = Eigen::internal;
  using Packet = ei::packet_traits<float>::type;
  const Packet m = ei::pset1<Packet>(0.999f), c = ei::pset1<Packet>(1e-3f);
  Packet y[12];
  for (int j = 0; j < 12; ++j) y[j] = ei::pset1<Packet>(0.1f * static_cast<float>(j));
  const long iterations = 20000000;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < iterations; ++k) {
#pragma GCC unroll 12
    for (int j = 0; j < 12; ++j) y[j] = ei::pmadd(y[j], m, c);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Packet sum = y[0];
  for (int j = 1; j < 12; ++j) sum = ei::padd(sum, y[j]);
  if (ei::predux(sum) == 12345.678f) std::printf(" ");  // keeps the loop
  return 12.0 * iterations / elapsed;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = edwa::defaultModelPath("model2_extended.json");
  double seconds = 2.0;
  std::vector<long> batches = {1, 100, 10000, 27200};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") { usage(); return 0; }
    if (i + 1 >= argc) { std::cerr << "mlp_bench: " << arg << " needs a value\n"; return 2; }
    const std::string value = argv[++i];
    if (arg == "--model") path = value;
    else if (arg == "--seconds") seconds = std::atof(value.c_str());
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
    std::printf("mlp_bench: %s (%s, layers %s), Eigen SIMD: %s, one thread\n", model.name().c_str(), path.c_str(),
                sizes.c_str(), Eigen::SimdInstructionSetsInUse());
    const long max_batch = *std::max_element(batches.begin(), batches.end());
    edwa::MlpEvaluator eval(model, max_batch);
    // Inputs spread like the training data: mean ± 1.5 std of each feature.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f);
    for (long c = 0; c < max_batch; ++c)
      for (int i = 0; i < model.inputCount(); ++i)
        eval.inputs()(i, c) = model.inputMean()[i] + u(rng) * model.inputStd()[i];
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
      std::printf("batch %6ld: %8.2f M evaluations/s best of 5 (median %6.2f; %6.1f ns per evaluation, %9.2f us per call)\n",
                  batch, best / 1e6, median / 1e6, 1e9 / best, 1e6 * batch / best);
    }
    // For comparison: the same network through Eigen's matrix products (GEMM) and Eigen's tanh on a
    // 10 000-sample batch (allocating temporaries; the evaluator avoids both costs).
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
      std::printf("reference, Eigen GEMM + tanh at batch %ld: %.2f M evaluations/s best of 5\n", n, best / 1e6);
    }
    // What this core allows at best: one evaluation's multiply-adds at the core's measured rate
    // (the tanh evaluations and the data movement come on top, on the same vector ports).
    {
      constexpr int lanes = Eigen::internal::packet_traits<float>::size;
      long macs = 0;
      for (const edwa::MlpLayer& l : model.layers()) macs += l.weights.size();
      const double rate = multiplyAddRate() * lanes;
      std::printf("this core: %.1f G float multiply-adds/s (%d lanes); one evaluation = %ld multiply-adds: the "
                  "multiply-adds alone allow at most %.1f M evaluations/s (the kernel reaches %.0f %% of that)\n",
                  rate / 1e9, lanes, macs, rate / macs / 1e6, at_10000 > 0 ? 100.0 * at_10000 * macs / rate : 0.0);
    }
    const double cycle = 800.0 * 34.0;
    if (at_10000 > 0)
      std::printf("target 20 M evaluations/s at batch 10000: %s (%.2f M/s)\n", at_10000 >= 20e6 ? "reached" : "NOT reached",
                  at_10000 / 1e6);
    if (at_cycle > 0)
      std::printf("planning cycle of 800 trajectories x 34 steps = %.0f evaluations in one batch: %.2f ms (target < 2 ms: %s)\n",
                  cycle, 1e3 * cycle / at_cycle, cycle / at_cycle < 2e-3 ? "reached" : "NOT reached");
  } catch (const std::exception& err) {
    std::cerr << "mlp_bench: " << err.what() << "\n";
    return 1;
  }
  return 0;
}
