// Memory before allocation (learner.h): every registered learner estimates what its fit allocates, and a
// fit beyond the memory budget stops with an InputError naming the size, before it allocates and with
// the model unchanged. The estimate of the normal equations is checked against the address space a fit
// really needs (a child process under RLIMIT_AS).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positive in Eigen's AVX-512 code
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "identification/test_problems.h"
#include "nf/core/check.h"
#include "nf/core/memory_budget.h"
#include "nf/core/yaml_reader.h"
#include "nf/identification/learner_registry.h"
#include "nf/identification/least_squares_learners.h"

namespace nf {
namespace {

std::vector<std::string> AllNames() {
  std::vector<std::string> names;
  for (const auto& e : AvailableLearners()) names.push_back(e.name);
  return names;
}

// The learners that create their model (LearnerSpecs::creates_model).
std::vector<std::string> CreatorNames() {
  std::vector<std::string> names;
  for (const std::string& name : AllNames()) {
    if (CreateLearner(name)->specs().creates_model) names.push_back(name);
  }
  return names;
}

// A grid of `inputs` inputs x `sets` Gaussian sets and n samples of a smooth function in [-1, 1]^inputs.
struct Problem {
  FuzzySystem model;
  Dataset data;
};
Problem GridProblem(int inputs, int sets, int n) {
  std::vector<Partition> partitions;
  Dataset data;
  for (int j = 0; j < inputs; ++j) {
    partitions.push_back(Partition::Uniform("x" + std::to_string(j), -1.0, 1.0, sets));
    data.input_names.push_back("x" + std::to_string(j));
  }
  data.output_name = "y";
  data.inputs.resize(n, inputs);
  data.outputs.resize(n);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < n; ++k) {
    double y = 0.0;
    for (int j = 0; j < inputs; ++j) {
      data.inputs(k, j) = u(rng);
      y += std::sin(2.0 * data.inputs(k, j));
    }
    data.outputs[k] = y;
  }
  return {FuzzySystem(partitions, "y"), data};
}

class LearnerMemory : public ::testing::TestWithParam<std::string> {};

TEST_P(LearnerMemory, EstimateIsPositiveAndGrowsWithTheRuleBase) {
  const auto learner = CreateLearner(GetParam());
  const Problem small = GridProblem(2, 4, 100), large = GridProblem(2, 40, 100);
  const MemoryEstimate a = learner->EstimateMemory(small.data, small.model);
  const MemoryEstimate b = learner->EstimateMemory(large.data, large.model);
  EXPECT_GT(a.bytes, 8.0 * small.model.num_rules());
  EXPECT_GT(b.bytes, a.bytes);
  EXPECT_FALSE(b.what.empty());
  EXPECT_FALSE(b.advice.empty());
}

TEST_P(LearnerMemory, AFitBeyondTheLimitStopsFirstWithTheSizeAndTheModelUnchanged) {
  const auto learner = CreateLearner(GetParam());
  Problem p = GridProblem(2, 6, 200);
  p.model.set_conclusions(Eigen::VectorXd::LinSpaced(p.model.num_rules(), -1.0, 2.0));
  const FuzzySystem before = p.model;
  const MemoryEstimate estimate = learner->EstimateMemory(p.data, p.model);
  const ScopedMemoryLimit limit(0.5 * estimate.bytes);
  try {
    learner->Fit(p.data, &p.model);
    FAIL() << GetParam() << " fitted beyond the limit";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("learner '" + GetParam() + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(" would take " + FormatBytes(estimate.bytes)), std::string::npos) << message;
    EXPECT_NE(message.find("more than the --max-memory limit of " + FormatBytes(0.5 * estimate.bytes)),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(estimate.advice), std::string::npos) << message;
  }
  EXPECT_TRUE(p.model == before);
}

TEST_P(LearnerMemory, AFitWithinItsEstimateRuns) {
  const auto learner = CreateLearner(GetParam());
  const Dataset data = testing::TargetData(150);
  FuzzySystem model = testing::StartSystem();
  if (learner->specs().creates_model) {
    // A learner that builds its own model starts a chain (Create); it is given no model to estimate from.
    std::unique_ptr<TunableModel> created;
    const ScopedMemoryLimit limit(learner->EstimateCreateMemory(data, 0).bytes);
    const LearnerSummary summary = learner->Create(data, 0, &created);
    EXPECT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
    EXPECT_NE(created, nullptr);
    return;
  }
  const ScopedMemoryLimit limit(learner->EstimateMemory(data, model).bytes);
  const LearnerSummary summary = learner->Fit(data, &model);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
}

// 7 inputs x 5 sets (78,125 rules): the learners with matrices of the rules' or the parameters' size
// would need tens of GB; they stop at once with an InputError (not std::bad_alloc) even without a limit.
// With a 64 MB limit, so are those whose estimate exceeds it.
TEST_P(LearnerMemory, AModelFarTooLargeFailsFastWithoutAllocating) {
  const auto learner = CreateLearner(GetParam());
  Problem p = GridProblem(7, 5, 400);
  const MemoryEstimate estimate = learner->EstimateMemory(p.data, p.model);
  if (estimate.bytes > 1e12) {
    EXPECT_THROW(learner->Fit(p.data, &p.model), InputError);
  }
  const ScopedMemoryLimit limit(64e6);
  if (estimate.bytes > 64e6) {
    EXPECT_THROW(learner->Fit(p.data, &p.model), InputError);
  }
}

INSTANTIATE_TEST_SUITE_P(AllLearners, LearnerMemory, ::testing::ValuesIn(AllNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// The learners that create their model estimate Create() from the data and their options: positive,
// growing with the samples, and a Create() beyond the limit stops first with the size, creating nothing.
class CreatorMemory : public ::testing::TestWithParam<std::string> {};

TEST_P(CreatorMemory, EstimateIsPositiveAndGrowsWithTheData) {
  const auto learner = CreateLearner(GetParam());
  const Problem small = GridProblem(2, 2, 100), large = GridProblem(2, 2, 5000);
  for (int order : {0, 1}) {
    const MemoryEstimate a = learner->EstimateCreateMemory(small.data, order);
    const MemoryEstimate b = learner->EstimateCreateMemory(large.data, order);
    EXPECT_GT(a.bytes, 8.0 * 3 * small.data.num_samples()) << "order " << order;  // at least the joint data
    EXPECT_GT(b.bytes, a.bytes) << "order " << order;
    EXPECT_FALSE(b.what.empty());
    EXPECT_FALSE(b.advice.empty());
  }
}

TEST_P(CreatorMemory, ACreateBeyondTheLimitStopsFirstWithTheSizeAndCreatesNothing) {
  const auto learner = CreateLearner(GetParam());
  const Problem p = GridProblem(2, 2, 400);
  const MemoryEstimate estimate = learner->EstimateCreateMemory(p.data, 1);
  const ScopedMemoryLimit limit(0.5 * estimate.bytes);
  std::unique_ptr<TunableModel> created;
  try {
    learner->Create(p.data, 1, &created);
    FAIL() << GetParam() << " created beyond the limit";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("learner '" + GetParam() + "': " + estimate.what), std::string::npos) << message;
    EXPECT_NE(message.find(" would take " + FormatBytes(estimate.bytes)), std::string::npos) << message;
    EXPECT_NE(message.find(estimate.advice), std::string::npos) << message;
  }
  EXPECT_EQ(created, nullptr);
}

// Within its estimate, a first-order Create() on more data runs (the normal equations that subclust
// checks after the clustering included).
TEST_P(CreatorMemory, AFirstOrderCreateWithinItsEstimateRuns) {
  const auto learner = CreateLearner(GetParam());
  const Problem p = GridProblem(3, 2, 2000);
  const ScopedMemoryLimit limit(learner->EstimateCreateMemory(p.data, 1).bytes);
  std::unique_ptr<TunableModel> created;
  const LearnerSummary summary = learner->Create(p.data, 1, &created);
  EXPECT_TRUE(summary.IsSolutionUsable()) << summary.FullReport();
  EXPECT_NE(created, nullptr);
}

INSTANTIATE_TEST_SUITE_P(Creators, CreatorMemory, ::testing::ValuesIn(CreatorNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(CreatorMemory, EveryCreatorIsCovered) {
  const std::vector<std::string> creators = CreatorNames();
  for (const char* name : {"arx", "fcm", "subclust"}) {
    EXPECT_NE(std::find(creators.begin(), creators.end(), name), creators.end()) << name;
  }
}

// fcm's estimate grows with its clusters (its matrices are clusters x samples).
TEST(CreatorMemory, FcmEstimateGrowsWithTheClusters) {
  const Problem p = GridProblem(2, 2, 1000);
  std::vector<double> bytes;
  for (const char* clusters : {"2", "20"}) {
    YamlReader options(YAML::Load(std::string("{clusters: ") + clusters + "}"), "--set");
    const auto learner = CreateLearner("fcm", &options);
    bytes.push_back(learner->EstimateCreateMemory(p.data, 1).bytes);
  }
  EXPECT_GT(bytes[1], bytes[0] + 8.0 * 18 * 1000 * 3);
}

double VirtualMemoryBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmSize:", 0) == 0) return std::stod(line.substr(7)) * 1024.0;
  }
  return 0.0;
}

// Runs an ls_conclusions fit of `p` in a child process whose address space may grow by `extra` bytes
// only. 0: the fit succeeded; 3: it ran out of memory (std::bad_alloc); other: it failed otherwise.
int FitUnderAddressLimit(Problem* p, double extra) {
  const pid_t child = fork();
  if (child == 0) {
    const double limit = VirtualMemoryBytes() + extra;
    const rlimit r{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
    if (setrlimit(RLIMIT_AS, &r) != 0) _exit(4);
    try {
      LsConclusionsLearner learner;
      _exit(learner.Fit(p->data, &p->model).IsSolutionUsable() ? 0 : 1);
    } catch (const std::bad_alloc&) {
      _exit(3);
    } catch (...) {
      _exit(5);
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 6;
}

// The normal equations of 64 x 64 = 4096 conclusions (2 R^2 doubles, 268 MB): the fit runs within its
// estimate (plus a margin for the allocator) and not within a third of it, so the estimate bounds what
// the fit allocates and is of the right size.
TEST(LsConclusionsMemory, EstimateBoundsTheAddressSpaceTheFitNeeds) {
  // Under AddressSanitizer the process maps terabytes of shadow memory and its allocator aborts instead of
  // throwing std::bad_alloc, so an address-space limit measures nothing there; the Release build runs it.
  const char* sanitizer = std::getenv("NFDRIVE_UNDER_SANITIZER");
  if (sanitizer != nullptr && std::string(sanitizer) == "1")
    GTEST_SKIP() << "RLIMIT_AS cannot bound a sanitized process (shadow memory); run in the Release build";
  Problem p = GridProblem(2, 64, 2000);
  const double estimate = LsConclusionsLearner().EstimateMemory(p.data, p.model).bytes;
  ASSERT_GT(estimate, 2.0 * 8.0 * 4096.0 * 4096.0);
  EXPECT_EQ(FitUnderAddressLimit(&p, estimate + 64e6), 0);
  EXPECT_EQ(FitUnderAddressLimit(&p, estimate / 3.0), 3);
}

// The sparse paths of a truncated basis: the resident memory a fit touches at its peak (the rows of
// Phi, the Gram matrix and its factor, or cg's blocks and vectors) stays within EstimateMemory, and
// above a third of it, on the sparse Cholesky (compressed rows; nearly dense rows at tau = 1e-6, sparse
// ones at 1e-2) and on cg (blocks for the product t-norm, compressed rows for the minimum).
struct SparseCase {
  int inputs, sets, samples;
  double tau;
  NormalEquationsSolver solver;
  TNorm t_norm;
};

class LsConclusionsSparseMemory : public ::testing::TestWithParam<SparseCase> {};

TEST_P(LsConclusionsSparseMemory, EstimateBoundsTheResidentPeak) {
  // Under AddressSanitizer the resident set holds shadow memory and redzones besides what the fit
  // allocates; the Release build runs it.
  const char* sanitizer = std::getenv("NFDRIVE_UNDER_SANITIZER");
  if (sanitizer != nullptr && std::string(sanitizer) == "1")
    GTEST_SKIP() << "the resident set of a sanitized process holds shadow memory; run in the Release build";
  const SparseCase c = GetParam();
  Problem p = GridProblem(c.inputs, c.sets, c.samples);
  p.model.set_t_norm(c.t_norm);
  LsConclusionsLearner::Options options;
  options.basis_truncation = c.tau;
  options.solver = c.solver;
  LsConclusionsLearner learner(options);
  const double estimate = learner.EstimateMemory(p.data, p.model).bytes;
  PeakResidentBytes peak;
  peak.Start();
  const LearnerSummary summary = learner.Fit(p.data, &p.model);
  const double bytes = peak.Bytes();
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  if (std::isnan(bytes)) GTEST_SKIP() << "/proc/self/clear_refs cannot reset the resident high-water mark";
  EXPECT_LE(bytes, estimate) << FormatBytes(bytes) << " touched, estimate " << FormatBytes(estimate);
  EXPECT_GE(bytes, estimate / 3.0) << FormatBytes(bytes) << " touched, estimate " << FormatBytes(estimate);
}

INSTANTIATE_TEST_SUITE_P(
    Solvers, LsConclusionsSparseMemory,
    ::testing::Values(
        SparseCase{4, 5, 6000, 1e-6, NormalEquationsSolver::kSparseCholesky, TNorm::kProduct},
        SparseCase{3, 11, 20000, 1e-2, NormalEquationsSolver::kSparseCholesky, TNorm::kProduct},
        SparseCase{5, 5, 20000, 1e-2, NormalEquationsSolver::kConjugateGradient, TNorm::kProduct},
        SparseCase{4, 5, 20000, 1e-2, NormalEquationsSolver::kConjugateGradient, TNorm::kMinimum}),
    [](const ::testing::TestParamInfo<SparseCase>& info) {
      const SparseCase& c = info.param;
      return std::to_string(c.inputs) + "x" + std::to_string(c.sets) + "_" + ToString(c.solver) + "_" +
             (c.t_norm == TNorm::kProduct ? "product" : "minimum") + "_" + std::to_string(info.index);
    });

}  // namespace
}  // namespace nf
