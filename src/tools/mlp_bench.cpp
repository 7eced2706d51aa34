// mlp_bench: single-thread throughput of batched MLP inference (MlpEvaluator), in evaluations
// (samples) per second at batch sizes 1, 100, 1 000, 3 200 (the energy critic's batch: 4 points
// of each of 20 × 40 candidates), 10 000 and 27 200 (800 trajectories × 34 steps in one batch),
// for every MLP kernel this CPU runs (generic: the
// build's target; avx2, avx512: chosen at run time, the default is the widest), against the bound
// the core's multiply-add rate puts on each, measured in the same run. Writes
// report/mlp_bench.{json,md} with the machine (CPU model, flags, the kernel selected).
//
// Timing: each figure is per second of this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), the
// kernel and the bound alike, in alternating rounds (bound, kernel, bound, kernel, ...), best of
// the rounds: on a shared machine wall time would count the time other processes had the core.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"

namespace edwa {
namespace {

constexpr int kRounds = 7;  // alternating bound / kernel rounds per batch size

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<std::string> splitList(const std::string& value) {
  std::vector<std::string> out;
  for (std::size_t s = 0; s <= value.size();) {
    const std::size_t e = std::min(value.find(',', s), value.size());
    if (e > s) out.push_back(value.substr(s, e - s));
    s = e + 1;
  }
  return out;
}

// The CPU as /proc/cpuinfo names it ("model name") and its flags line; "unknown" where absent.
void cpuInfo(std::string& model, std::string& flags) {
  model = "unknown", flags = "";
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t") + 1);
    const std::string value = colon + 2 <= line.size() ? line.substr(colon + 2) : "";
    if (key == "model name" && model == "unknown") model = value;
    if (key == "flags" && flags.empty()) flags = value;
  }
}

// The flags that decide the kernels, those of the CPU's flags line that are present.
std::string vectorFlags(const std::string& flags) {
  std::string out;
  for (const char* f : {"sse2", "avx", "avx2", "fma", "avx512f", "avx512vl", "avx512bw", "avx512dq", "avx512cd"})
    if ((" " + flags + " ").find(std::string(" ") + f + " ") != std::string::npos) out += (out.empty() ? "" : " ") + std::string(f);
  return out;
}

struct BatchResult {
  long batch = 0;
  double best = 0.0, median = 0.0;     // evaluations per CPU second
  double bound_best = 0.0;             // multiply-adds per CPU second, best of the rounds
  double share_best = 0.0;             // best / (bound_best / multiply-adds per evaluation)
  double share_median = 0.0;           // median over the rounds of (round's rate / round's bound)
  double wall_best = 0.0;              // evaluations per wall second, best round
};

int run(int argc, char** argv) {
  std::string path = defaultModelPath("model2_extended.json");
  std::string out_dir = std::string(EDWA_SOURCE_DIR) + "/report";
  double seconds = 2.0;
  std::vector<long> batches = {1, 100, 1000, 3200, 10000, 27200};
  std::vector<MlpKernel> kernels;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << "usage: mlp_bench [--model FILE] [--seconds S] [--batches LIST] [--kernels LIST] [--out-dir DIR]\n"
                   "  --model    model file (default: the package's models/model2_extended.json)\n"
                   "  --seconds  kernel CPU time per batch size, split in 7 rounds (default 2.0)\n"
                   "  --batches  comma-separated batch sizes (default 1,100,1000,3200,10000,27200)\n"
                   "  --kernels  comma-separated MLP kernels to measure (default: every one this CPU runs)\n"
                   "  --out-dir  where mlp_bench.{json,md} are written (default: the package's report/)\n";
      return 0;
    }
    if (i + 1 >= argc) throw InvalidInput("argument " + arg, "no value", "a value after it");
    const std::string value = argv[++i];
    if (arg == "--model") path = value;
    else if (arg == "--out-dir") out_dir = value;
    else if (arg == "--seconds") {
      seconds = std::atof(value.c_str());
      if (!(seconds > 0)) throw InvalidInput("--seconds", "'" + value + "'", "a positive number of seconds");
    } else if (arg == "--kernels") {
      for (const std::string& name : splitList(value)) {
        bool found = false;
        for (MlpKernel k : availableMlpKernels())
          if (name == toString(k)) kernels.push_back(k), found = true;
        if (!found) throw InvalidInput("--kernels", "'" + name + "'", "a kernel this CPU runs");
      }
    } else if (arg == "--batches") {
      batches.clear();
      for (const std::string& b : splitList(value)) {
        const long n = std::atol(b.c_str());
        if (n < 1) throw InvalidInput("--batches", "'" + b + "'", "a batch size of at least 1");
        batches.push_back(n);
      }
      if (batches.empty()) throw InvalidInput("--batches", "'" + value + "'", "at least one batch size");
    } else {
      throw InvalidInput("argument", "'" + arg + "'", "--model, --seconds, --batches, --kernels or --out-dir");
    }
  }
  const MlpModel model = MlpModel::load(path);
  std::string sizes = std::to_string(model.inputCount());
  for (const MlpLayer& l : model.layers()) sizes += "-" + std::to_string(l.weights.rows());
  if (kernels.empty()) kernels = availableMlpKernels();
  std::string available;
  for (MlpKernel k : availableMlpKernels()) available += std::string(available.empty() ? "" : ", ") + toString(k);
  const MlpKernel selected = defaultMlpKernel();
  std::string cpu_model, cpu_flags;
  cpuInfo(cpu_model, cpu_flags);
  const std::string vflags = vectorFlags(cpu_flags);
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  std::printf("mlp_bench: %s (%s, layers %s), one thread\n", model.name().c_str(), path.c_str(), sizes.c_str());
  std::printf("CPU: %s; vector flags: %s; load average %.2f\n", cpu_model.c_str(), vflags.c_str(), load[0]);
  std::printf("MLP kernels this CPU runs: %s; selected at run time: %s (the widest, or $EDWA_MLP_KERNEL); the rest "
              "of the build is compiled for Eigen SIMD %s\n",
              available.c_str(), toString(selected), Eigen::SimdInstructionSetsInUse());
  const long max_batch = *std::max_element(batches.begin(), batches.end());
  MlpEvaluator eval(model, max_batch);
  // Inputs spread like the training data: mean ± 1.5 std of each feature.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  for (long c = 0; c < max_batch; ++c)
    for (int i = 0; i < model.inputCount(); ++i) eval.inputs()(i, c) = model.inputMean()[i] + u(rng) * model.inputStd()[i];
  long macs = 0, tanhs = 0;
  for (std::size_t l = 0; l < model.layers().size(); ++l) {
    macs += model.layers()[l].weights.size();
    if (l + 1 < model.layers().size()) tanhs += model.layers()[l].weights.rows();
  }
  std::printf("one evaluation: %ld multiply-adds, %ld tanh\n", macs, tanhs);

  JsonWriter js;
  js.beginObject()
      .field("model", model.name())
      .field("layers", sizes)
      .field("multiply_adds_per_evaluation", static_cast<std::int64_t>(macs))
      .field("tanh_per_evaluation", static_cast<std::int64_t>(tanhs))
      .key("machine")
      .beginObject()
      .field("cpu_model", cpu_model)
      .field("vector_flags", vflags)
      .field("cpu_flags", cpu_flags)
      .field("load_average_1min", load[0])
      .field("kernels_available", available)
      .field("kernel_selected", toString(selected))
      .field("build_simd", Eigen::SimdInstructionSetsInUse())
      .endObject()
      .field("timing", "per second of the thread's CPU time; kernel and bound in 7 alternating rounds, best of them")
      .key("kernels")
      .beginArray();
  std::ostringstream md;
  char load_text[32];
  std::snprintf(load_text, sizeof load_text, "%.2f", load[0]);
  md << "# mlp_bench\n\nBatched MLP inference (MlpEvaluator), one thread: " << model.name() << " (layers " << sizes
     << "; one evaluation = " << macs << " multiply-adds and " << tanhs << " tanh), float32.\n\n"
     << "Machine: " << cpu_model << "; vector flags: " << vflags << "; load average " << load_text
     << " at start. Kernels this CPU runs: " << available << "; selected at run time: **" << toString(selected)
     << "**; the rest of the build is compiled for Eigen SIMD " << Eigen::SimdInstructionSetsInUse() << ".\n\n"
     << "Timing: evaluations per second of this thread's CPU time (the machine may be shared: wall time would count "
        "the time other processes had the core); the kernel and the bound, a pure multiply-add loop with the "
        "kernel's vectors (16 independent chains with AVX-512, 12 with 16-register AVX2 and SSE), in " << kRounds << " alternating rounds, best of them. "
        "*Share of bound* = evaluations/s × multiply-adds per evaluation ÷ multiply-adds/s.\n\n"
     << "| kernel | batch | M evaluations/s (best) | median | ns per evaluation | bound [G multiply-adds/s] | "
        "bound [M evaluations/s] | share of bound (best / median of rounds) | wall M evaluations/s |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::ostringstream notes;
  for (const MlpKernel kernel : kernels) {
    eval.useKernel(kernel);
    const char* name = toString(kernel);
    // Bound rounds of ~20 ms of CPU each: iterations for that from a first short measurement.
    const double rate0 = mlpKernelMultiplyAddRate(kernel, 200000);
    const long fma_iters = std::max<long>(1000, static_cast<long>(0.02 * rate0 / (16.0 * mlpKernelWidth(kernel))));
    std::vector<BatchResult> results;
    for (const long batch : batches) {
      eval.evaluate(batch);  // warm-up
      BatchResult r;
      r.batch = batch;
      std::vector<double> rates, shares;
      for (int round = 0; round < kRounds; ++round) {
        const double bound = mlpKernelMultiplyAddRate(kernel, fma_iters);
        long calls = 0;
        const double t0 = threadCpuSeconds();
        const auto w0 = std::chrono::steady_clock::now();
        double elapsed = 0.0;
        do {
          for (int k = 0; k < 4; ++k) eval.evaluate(batch);
          calls += 4;
          elapsed = threadCpuSeconds() - t0;
        } while (elapsed < seconds / kRounds);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
        const double rate = static_cast<double>(calls) * batch / elapsed;
        rates.push_back(rate);
        shares.push_back(rate * macs / bound);
        r.bound_best = std::max(r.bound_best, bound);
        r.wall_best = std::max(r.wall_best, static_cast<double>(calls) * batch / wall);
      }
      std::sort(rates.begin(), rates.end());
      std::sort(shares.begin(), shares.end());
      r.best = rates.back();
      r.median = rates[kRounds / 2];
      r.share_best = r.best * macs / r.bound_best;
      r.share_median = shares[kRounds / 2];
      results.push_back(r);
      std::printf("[%s] batch %6ld: %7.2f M evaluations/s (median %6.2f; %6.1f ns each); bound %.1f G multiply-adds/s "
                  "= %.1f M evaluations/s: %.0f %% of it (median of rounds %.0f %%); wall %.2f M/s\n",
                  name, batch, r.best / 1e6, r.median / 1e6, 1e9 / r.best, r.bound_best / 1e9, r.bound_best / macs / 1e6,
                  100 * r.share_best, 100 * r.share_median, r.wall_best / 1e6);
      char row[512];
      std::snprintf(row, sizeof row, "| %s | %ld | %.2f | %.2f | %.1f | %.1f | %.1f | %.0f %% / %.0f %% | %.2f |\n", name,
                    batch, r.best / 1e6, r.median / 1e6, 1e9 / r.best, r.bound_best / 1e9, r.bound_best / macs / 1e6,
                    100 * r.share_best, 100 * r.share_median, r.wall_best / 1e6);
      md << row;
    }
    // Where the time beyond the bound goes: the tanh pass alone, timed the same way (best of 3).
    // Passes of at most 40 × 64 values: ~20 ms rounds from a first short measurement.
    const long tanh_passes = std::max<long>(100, static_cast<long>(0.02 * mlpKernelTanhRate(kernel, 100) / 2560));
    double tanh_rate = 0.0, bound = 0.0;
    for (int round = 0; round < 3; ++round) {
      bound = std::max(bound, mlpKernelMultiplyAddRate(kernel, fma_iters));
      tanh_rate = std::max(tanh_rate, mlpKernelTanhRate(kernel, tanh_passes));
    }
    const double ns_macs = 1e9 * macs / bound, ns_tanh = 1e9 * tanhs / tanh_rate;
    std::printf("[%s] one evaluation: multiply-adds at the bound %.1f ns + tanh pass alone (%.2f G tanh/s) %.1f ns = "
                "%.1f ns, i.e. %.1f M evaluations/s, %.0f %% of the bound, before any other work\n",
                name, ns_macs, tanh_rate / 1e9, ns_tanh, ns_macs + ns_tanh, 1e3 / (ns_macs + ns_tanh),
                100 * ns_macs / (ns_macs + ns_tanh));
    char note[512];
    std::snprintf(note, sizeof note,
                  "- %s: one evaluation's %ld multiply-adds take %.1f ns at the bound; its %ld tanh, timed alone "
                  "(%.2f G tanh/s), %.1f ns: together %.1f ns, %.0f %% of the bound before loads, stores and "
                  "the input and output standardisation.\n",
                  name, macs, ns_macs, tanhs, tanh_rate / 1e9, ns_tanh, ns_macs + ns_tanh, 100 * ns_macs / (ns_macs + ns_tanh));
    notes << note;
    js.beginObject()
        .field("kernel", name)
        .field("width", mlpKernelWidth(kernel))
        .field("tanh_per_second", tanh_rate)
        .field("multiply_adds_per_second_for_tanh_check", bound)
        .key("batches")
        .beginArray();
    for (const BatchResult& r : results)
      js.beginObject()
          .field("batch", static_cast<std::int64_t>(r.batch))
          .field("evaluations_per_second", r.best)
          .field("evaluations_per_second_median", r.median)
          .field("bound_multiply_adds_per_second", r.bound_best)
          .field("bound_evaluations_per_second", r.bound_best / macs)
          .field("share_of_bound", r.share_best)
          .field("share_of_bound_median", r.share_median)
          .field("wall_evaluations_per_second", r.wall_best)
          .endObject();
    js.endArray().endObject();
  }
  js.endArray().endObject();
  md << "\nWhere the rest goes (the multiply-adds at the bound, plus the kernel's tanh pass timed alone):\n\n"
     << notes.str()
     << "\nThe planner's energy critic evaluates one batch of 3200 (4 points of each of 20 × 40 candidates) per cycle "
        "(planner_bench, report/planner_bench.md).\n";
  writeTextFile(out_dir + "/mlp_bench.json", js.text() + "\n", "--out-dir");
  writeTextFile(out_dir + "/mlp_bench.md", md.str(), "--out-dir");
  std::printf("wrote %s/mlp_bench.{json,md}\n", out_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("mlp_bench", edwa::run, argc, argv); }
