// How cost grows with the rules and the samples. Grid models of m = 1..8 inputs with n = 2..11 Gaussian
// sets each (n^m rules, 2 to 10^6; product t-norm, every universe [0, 1], sets at 60% width) on
// uniformly drawn points, and 10^3..10^6 samples of a smooth target. Each case is one benchmark named
//   <family>/<m>x<n>[/samples:<N>][/<variant>:<value>]
// with the counters inputs, sets, rules and samples:
//  - single: Y(x) at one point (FuzzySystem::Evaluate, eq. 5), cycling through 4096 points;
//  - fuzzylite: the peer's engine on the same model and points (fuzzylite_peer.h), for models of at
//    most kFuzzyliteMaxRules rules. nfdrive's single-point time on the same points is measured in the
//    same benchmark (counter nfdrive_ns) and the ratio fuzzylite / nfdrive is the counter `ratio`;
//  - batch: Y at N points, FuzzySystem::EvaluateBatch;
//  - gd_epoch: one epoch of eq. (35) over N samples, TunableModel::ConsequentGradientEpoch;
//  - ls_conclusions: one LsConclusionsLearner fit on N samples (10^3..10^4.5), with the counters
//    estimate_bytes (Learner::EstimateMemory) and peak_bytes (measured: see PeakResidentBytes).
//    A fit whose estimate exceeds the memory budget (nf/core/memory_budget.h: what the system has
//    available and --max-memory) is not attempted: it is reported as skipped with RequireMemory's
//    message, which states the size.
// Besides the grid, the cases of the goals, on 20,000 samples (kGoalSamples), and variants:
//  - threads:1 and threads:2: batch by ParallelOutputBatch, and ls_conclusions with Learner::Fit's
//    thread count (its assembly on the threads; and the 6 x 5 and 7 x 5 goal fits at truncation 1e-2,
//    cg's products on them), in wall time (UseRealTime: the CPU time of the benchmark thread would not
//    count the other thread);
//  - truncation:1e-06, for models of 625 rules or more: gd_epoch by FuzzySystem::TruncatedGradientEpoch
//    and ls_conclusions with basis_truncation = 1e-6 (sparse normal equations, the solver chosen by
//    `auto`), nf/core/basis_truncation.h, beside the exact basis of the same case; truncation:1e-02
//    also for the goal cases (the 8 x 5 gd_epoch, the 6 x 5 and 7 x 5 ls_conclusions fits).
// Batch and gd cases stop at rules x N <= the run's cap, ls cases (other than those skipped for memory)
// at the cost of their solve, N prod_j n_j (n_j + 1) / 2 + R^3 / 3 <= the ls cap (the assembly's GEMM
// and the Cholesky factor), truncated ls cases at rules x N <= 1e8; cases above a cap are not
// registered, so the table shows them as not run.
//
// Flags besides Google Benchmark's (which select and time the cases, e.g. --benchmark_filter):
//   --quick             the caps of a short run: rules x N <= 1e8 (truncated ls 1e6), ls solve <= 1e10,
//                       no goal cases
//   --max-memory=SIZE   the memory budget's process-wide limit (ParseMemorySize: "4G", "512M"); 8G
//                       unless given, to leave room for the other work on a shared machine
// Times are CPU time of the benchmark thread (the machine is shared). tests/benchmarks/scaling_plot.py
// turns the JSON output (--benchmark_out=FILE --benchmark_out_format=json) into the table and plot of
// tests/benchmarks/README.md.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "benchmarks/benchmark_util.h"
#include "benchmarks/fuzzylite_peer.h"
#include "nf/core/check.h"
#include "nf/core/fuzzy_system.h"
#include "nf/core/memory_budget.h"
#include "nf/core/parallel.h"
#include "nf/core/tunable_model.h"
#include "nf/identification/least_squares_learners.h"

namespace {

constexpr int kPoints = 4096;  // distinct points of the single-point cases
// fuzzylite's FLL import grows about with the square of the rules, which puts larger models out of a
// run's time.
constexpr double kFuzzyliteMaxRules = 20000;
constexpr double kAlpha = 0.5;  // learning rate of the eq. (35) epoch

// The model shapes: m inputs with n sets each.
struct Shape {
  int inputs, sets;
  double rules() const { return std::pow(static_cast<double>(sets), inputs); }
  std::string label() const { return std::to_string(inputs) + "x" + std::to_string(sets); }
};
constexpr Shape kShapes[] = {{1, 2},
                             {1, 11},
                             {2, 5},
                             {2, 11},
                             {3, 7},
                             {3, 11},
                             {4, 5},
                             {5, 5},
                             {6, 5},
                             {7, 5},
                             {8, 2},
                             {8, 5},
                             {6, 10}};
constexpr int kSamples[] = {1000, 10000, 100000, 1000000};
// The shapes of the thread-count variants (batch on 10^5 samples, or 10^4 where that is over the cap).
constexpr Shape kThreadShapes[] = {{3, 7}, {5, 5}, {6, 5}, {8, 5}};
constexpr int kLsSamples[] = {1000, 3162, 10000, 31623};

struct Caps {
  double rule_samples = 2e10;        // batch and gd: rules x N
  double ls_flops = 1.3e12;          // ls_conclusions: N prod_j n_j (n_j + 1) / 2 + R^3 / 3
  double sparse_rule_samples = 1e8;  // ls_conclusions with truncation: rules x N
  bool goals = true;                 // register the cases of the goals (kGoalSamples)
};

// The truncation variants: basis_truncation = kTruncation (nf/core/basis_truncation.h) beside the exact
// basis, for models of at least kTruncationMinRules rules.
constexpr double kTruncation = 1e-6;
constexpr double kTruncationMinRules = 625;
// The coarser threshold of the goal cases' variants (the 8 x 5 gd epoch, the 6 x 5 and 7 x 5 fits).
constexpr double kCoarseTruncation = 1e-2;

// "/truncation:1e-06" for tau = 1e-6; "" for 0.
std::string TruncationSuffix(double tau) {
  if (tau == 0.0) return "";
  char text[32];
  std::snprintf(text, sizeof text, "/truncation:%.0e", tau);
  return text;
}

// The goals are stated on 20,000 samples: 8 x 5 gd epoch, 6 x 5 and 7 x 5 ls_conclusions.
constexpr int kGoalSamples = 20000;

nf::FuzzySystem Model(const Shape& shape) {
  std::vector<nf::Partition> inputs;
  for (int j = 0; j < shape.inputs; ++j) {
    inputs.push_back(nf::Partition::Uniform("x" + std::to_string(j + 1), 0.0, 1.0, shape.sets));
  }
  nf::FuzzySystem model(std::move(inputs), "y");
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> conclusion(-1.0, 1.0);
  model.EditConclusions([&](auto& w) {
    for (Eigen::Index l = 0; l < w.size(); ++l) w[l] = conclusion(rng);
  });
  return model;
}

// N samples: inputs uniform on [0, 1]^m, the target sum_j sin(2 pi x_j + j).
nf::Dataset Data(const Shape& shape, int samples, std::uint64_t seed) {
  nf::Dataset data;
  for (int j = 0; j < shape.inputs; ++j) data.input_names.push_back("x" + std::to_string(j + 1));
  data.output_name = "y";
  data.inputs.resize(samples, shape.inputs);
  data.outputs.resize(samples);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < samples; ++k) {
    double y = 0.0;
    for (int j = 0; j < shape.inputs; ++j) {
      data.inputs(k, j) = unit(rng);
      y += std::sin(2.0 * M_PI * data.inputs(k, j) + j);
    }
    data.outputs[k] = y;
  }
  return data;
}

void SetShapeCounters(benchmark::State& state, const Shape& shape, int samples) {
  state.counters["inputs"] = shape.inputs;
  state.counters["sets"] = shape.sets;
  state.counters["rules"] = shape.rules();
  state.counters["samples"] = samples;
}

void BM_Single(benchmark::State& state, Shape shape) {
  const nf::FuzzySystem model = Model(shape);
  const nf::RowMatrixXd x = Data(shape, kPoints, 2).inputs;
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.Evaluate(std::span<const double>(x.row(k).data(), shape.inputs)));
    k = (k + 1) & (kPoints - 1);
  }
  SetShapeCounters(state, shape, 0);
}

// nfdrive's single-point time on the points of x [ns]: the fastest of three rounds over all of them,
// in CPU time of this thread.
double NfdriveSingleNanos(const nf::FuzzySystem& model, const nf::RowMatrixXd& x) {
  double best = std::numeric_limits<double>::infinity();
  for (int round = 0; round < 3; ++round) {
    int evaluations = 0;
    const double start = nf::bench::ThreadCpuSeconds();
    double elapsed = 0.0;
    do {
      for (int k = 0; k < x.rows(); ++k) {
        benchmark::DoNotOptimize(model.Evaluate(std::span<const double>(x.row(k).data(), x.cols())));
      }
      evaluations += static_cast<int>(x.rows());
      elapsed = nf::bench::ThreadCpuSeconds() - start;
    } while (elapsed < 0.05);
    best = std::min(best, 1e9 * elapsed / evaluations);
  }
  return best;
}

void BM_Fuzzylite(benchmark::State& state, Shape shape) {
  const nf::FuzzySystem model = Model(shape);
  const nf::RowMatrixXd x = Data(shape, kPoints, 2).inputs;
  const std::unique_ptr<fl::Engine> engine = nf::bench::FuzzyliteEngine(model);
  // The same model: fuzzylite's default settings drop firing strengths below its macheps (1e-6), so the
  // outputs agree to about that, not to rounding.
  const double ours_y = model.Evaluate(std::span<const double>(x.row(0).data(), shape.inputs));
  if (!(std::abs(nf::bench::FuzzyliteEvaluate(engine.get(), x.row(0).data()) - ours_y) <= 1e-4)) {
    state.SkipWithError("fuzzylite's output differs from nfdrive's on the same model");
    return;
  }
  const double start = nf::bench::ThreadCpuSeconds();
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nf::bench::FuzzyliteEvaluate(engine.get(), x.row(k).data()));
    k = (k + 1) & (kPoints - 1);
  }
  const double theirs =
      1e9 * (nf::bench::ThreadCpuSeconds() - start) / static_cast<double>(state.iterations());
  const double ours = NfdriveSingleNanos(model, x);
  SetShapeCounters(state, shape, 0);
  state.counters["nfdrive_ns"] = ours;
  state.counters["ratio"] = theirs / ours;
}

void BM_Batch(benchmark::State& state, Shape shape, int samples) {
  const nf::FuzzySystem model = Model(shape);
  const nf::RowMatrixXd x = Data(shape, samples, 3).inputs;
  Eigen::VectorXd y(samples);
  for (auto _ : state) {
    model.EvaluateBatch(x, y);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  SetShapeCounters(state, shape, samples);
}

// The thread-count variant of batch: ParallelOutputBatch (nf/core/parallel.h) on `threads` threads.
void BM_BatchThreads(benchmark::State& state, Shape shape, int samples, int threads) {
  const nf::FuzzySystem model = Model(shape);
  const nf::RowMatrixXd x = Data(shape, samples, 3).inputs;
  Eigen::VectorXd y(samples);
  for (auto _ : state) {
    nf::ParallelOutputBatch(model, x, y, threads);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  SetShapeCounters(state, shape, samples);
  state.counters["threads"] = threads;
}

// `tau` > 0: the epoch on the truncated basis, FuzzySystem::TruncatedGradientEpoch (basis_truncation.h).
void BM_GdEpoch(benchmark::State& state, Shape shape, int samples, double tau) {
  nf::FuzzySystem model = Model(shape);
  nf::TunableModel& tunable = model;
  const nf::Dataset data = Data(shape, samples, 4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(tau > 0.0 ? model.TruncatedGradientEpoch(data.inputs, data.outputs, kAlpha, tau)
                                       : tunable.ConsequentGradientEpoch(data.inputs, data.outputs, kAlpha));
    benchmark::ClobberMemory();
  }
  SetShapeCounters(state, shape, samples);
  state.counters["truncation"] = tau;
}

// `threads`: Learner::Fit's thread count (the assembly of the normal equations runs on them); `tau`:
// the option basis_truncation (sparse normal equations, the solver chosen by `auto`).
nf::LsConclusionsLearner::Options LsOptions(double tau) {
  nf::LsConclusionsLearner::Options options;
  options.basis_truncation = tau;
  return options;
}

void BM_LsConclusions(benchmark::State& state, Shape shape, int samples, int threads, double tau) {
  SetShapeCounters(state, shape, samples);
  state.counters["threads"] = threads;
  state.counters["truncation"] = tau;
  nf::FuzzySystem model = Model(shape);
  const nf::Dataset data = Data(shape, samples, 5);
  nf::LsConclusionsLearner learner(LsOptions(tau));
  const nf::MemoryEstimate estimate = learner.EstimateMemory(data, model);
  state.counters["estimate_bytes"] = estimate.bytes;
  try {
    nf::RequireMemory(estimate.bytes, estimate.what, estimate.advice);
  } catch (const nf::InputError& error) {
    state.SkipWithError(error.what());
    return;
  }
  nf::PeakResidentBytes peak;
  bool first = true;
  for (auto _ : state) {
    if (first) peak.Start();
    const nf::LearnerSummary summary = learner.Fit(data, &model, {}, threads);
    if (first) {
      state.PauseTiming();
      state.counters["peak_bytes"] = peak.Bytes();
      first = false;
      state.ResumeTiming();
    }
    if (!summary.IsSolutionUsable()) {
      state.SkipWithError(summary.message.c_str());
      break;
    }
  }
}

// N prod_j n_j (n_j + 1) / 2 + R^3 / 3: the multiply-adds of the separable assembly's GEMM and of the
// Cholesky factor of the R x R normal equations.
double LsFlops(const Shape& shape, int samples) {
  const double rules = shape.rules();
  return samples * std::pow(0.5 * shape.sets * (shape.sets + 1.0), shape.inputs) +
         rules * rules * rules / 3.0;
}

// Registers `name` (Google Benchmark copies it).
template <typename... Args>
benchmark::internal::Benchmark* Register(const std::string& name, Args&&... args) {
  return benchmark::RegisterBenchmark(name.c_str(), std::forward<Args>(args)...);
}

std::string SamplesSuffix(int samples) { return "/samples:" + std::to_string(samples); }

// True if an exact ls_conclusions fit of `shape` on `samples` samples would be refused for memory (such
// cases are registered whatever they cost, to show the refusal). The estimate of a truncated fit counts
// the kept entries of the data's rows, so those cases are registered by their cap alone and skipped, if
// need be, when they run.
bool LsRefused(const Shape& shape, int samples) {
  nf::Dataset sizes;
  sizes.inputs.setZero(samples, shape.inputs);
  sizes.outputs.setZero(samples);
  const double budget = std::min(nf::AvailableMemoryBytes(), nf::MemoryLimitBytes());
  return nf::LsConclusionsLearner().EstimateMemory(sizes, Model(shape)).bytes > budget;
}

void RegisterLs(const Shape& shape, int samples, double tau) {
  Register("ls_conclusions/" + shape.label() + SamplesSuffix(samples) + TruncationSuffix(tau),
           BM_LsConclusions,
           shape,
           samples,
           1,
           tau)
      ->Unit(benchmark::kMillisecond);
}

void RegisterGd(const Shape& shape, int samples, double tau) {
  Register("gd_epoch/" + shape.label() + SamplesSuffix(samples) + TruncationSuffix(tau),
           BM_GdEpoch,
           shape,
           samples,
           tau)
      ->Unit(benchmark::kMillisecond);
}

void RegisterCases(const Caps& caps) {
  for (const Shape& shape : kShapes) {
    Register("single/" + shape.label(), BM_Single, shape);
    if (shape.rules() <= kFuzzyliteMaxRules) {
      Register("fuzzylite/" + shape.label(), BM_Fuzzylite, shape)->Unit(benchmark::kMicrosecond);
    }
  }
  for (const Shape& shape : kShapes) {
    for (int samples : kSamples) {
      if (shape.rules() * samples > caps.rule_samples) continue;
      Register("batch/" + shape.label() + SamplesSuffix(samples), BM_Batch, shape, samples)
          ->Unit(benchmark::kMillisecond);
      RegisterGd(shape, samples, 0.0);
      if (shape.rules() >= kTruncationMinRules) RegisterGd(shape, samples, kTruncation);
    }
  }
  if (caps.goals) {
    for (double tau : {0.0, kTruncation}) {
      RegisterGd(Shape{8, 5}, kGoalSamples, tau);
      RegisterLs(Shape{6, 5}, kGoalSamples, tau);
      RegisterLs(Shape{7, 5}, kGoalSamples, tau);
    }
    RegisterGd(Shape{8, 5}, kGoalSamples, kCoarseTruncation);
    RegisterLs(Shape{6, 5}, kGoalSamples, kCoarseTruncation);
    RegisterLs(Shape{7, 5}, kGoalSamples, kCoarseTruncation);
  }
  // One and two threads of a case one after the other, in wall time (the benchmark thread's CPU time
  // would not count the other thread).
  auto threads_suffix = [](int threads) { return "/threads:" + std::to_string(threads); };
  if (caps.goals) {
    for (const Shape& shape : {Shape{6, 5}, Shape{7, 5}}) {
      for (int threads : {1, 2}) {
        Register("ls_conclusions/" + shape.label() + SamplesSuffix(kGoalSamples) +
                     TruncationSuffix(kCoarseTruncation) + threads_suffix(threads),
                 BM_LsConclusions,
                 shape,
                 kGoalSamples,
                 threads,
                 kCoarseTruncation)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
    }
  }
  for (const Shape& shape : kThreadShapes) {
    const int samples = shape.rules() * 1e5 <= caps.rule_samples ? 100000 : 10000;
    if (shape.rules() * samples > caps.rule_samples) continue;
    for (int threads : {1, 2}) {
      Register("batch/" + shape.label() + SamplesSuffix(samples) + threads_suffix(threads),
               BM_BatchThreads,
               shape,
               samples,
               threads)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  for (const Shape& shape : {Shape{3, 11}, Shape{5, 5}}) {
    const int samples = kLsSamples[std::size(kLsSamples) - 1];
    if (LsFlops(shape, samples) > caps.ls_flops) continue;
    for (int threads : {1, 2}) {
      Register("ls_conclusions/" + shape.label() + SamplesSuffix(samples) + threads_suffix(threads),
               BM_LsConclusions,
               shape,
               samples,
               threads,
               0.0)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  for (const Shape& shape : kShapes) {
    for (int samples : kLsSamples) {
      if (LsRefused(shape, samples) || LsFlops(shape, samples) <= caps.ls_flops) {
        RegisterLs(shape, samples, 0.0);
      }
      if (shape.rules() >= kTruncationMinRules && shape.rules() * samples <= caps.sparse_rule_samples) {
        RegisterLs(shape, samples, kTruncation);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Caps caps;
  double max_memory = 8e9;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--quick") {
      caps.rule_samples = 1e8;
      caps.ls_flops = 1e10;
      caps.sparse_rule_samples = 1e6;
      caps.goals = false;
    } else if (arg.rfind("--max-memory=", 0) == 0) {
      try {
        max_memory = nf::ParseMemorySize(arg.substr(std::strlen("--max-memory=")), "--max-memory");
      } catch (const nf::InputError& error) {
        std::fprintf(stderr, "scaling_benchmark: error: %s\n", error.what());
        return 2;
      }
    } else {
      rest.push_back(argv[i]);
    }
  }
  nf::SetMemoryLimitBytes(max_memory);
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
  RegisterCases(caps);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
