// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "nf/identification/least_squares_learners.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "learner_util.h"
#include "sparse_normal_equations.h"
#include "nf/core/basis_truncation.h"
#include "nf/core/memory_budget.h"
#include "nf/core/parallel.h"
#include "nf/identification/fuzzy_residuals.h"
#include "nf/identification/metrics.h"

namespace nf {

namespace {
constexpr const char* kNormalEquationsAdvice =
    "use fewer sets per input or fewer inputs, or a learner that needs no normal equations (cluster, gd)";

// Index of the product m_a m_b (a <= b) in the packed upper triangle of m m'.
inline int Packed(int a, int b) { return b * (b + 1) / 2 + a; }

// packed[P(a, b)] = m_a m_b for a <= b (s (s + 1) / 2 values).
void PackedOuter(const double* m, int s, double* packed) {
  for (int b = 0; b < s; ++b) {
    for (int a = 0; a <= b; ++a) packed[Packed(a, b)] = m[a] * m[b];
  }
}

// gram = Phi' W Phi / N (lower triangle) and rhs = Phi' W y / N, `weights` empty: W = I.
//
// For the product t-norm, phi(x_k) = m_0 (x) m_1 (x) ... (x) m_last (the normalised memberships of
// every input), so every entry of Phi' W Phi is a sum over k of products w_k prod_j m_{j,a_j} m_{j,b_j}
// that is symmetric in each input's pair (a_j, b_j) separately. The distinct sums are
//   S = sum_k [w_k P(m_0) (x) ... (x) P(m_{last-1})] P(m_last)',
// P(m) the packed upper triangle of m m' (s (s + 1) / 2 values): one GEMM over blocks of samples, of
// prod_j s_j (s_j + 1) / 2 entries in all (51,744 for 7 x 11 x 7 sets, against 145,530 in the lower
// triangle of the 539 x 539 gram), then scattered into the gram. Phi' W y = sum_k (w_k y_k m_0)
// (x) tail_k is one more GEMM. Samples that are not separable are added by a plain rank update.
//
// On `threads` threads: the samples in fixed chunks of kNormalEquationsChunk (ParallelForInOrder),
// each chunk's factors and partial sums on one worker, the partial sums added to S in chunk order, so
// that the sums are the same, bit for bit, for every thread count. Fewer workers run where the memory
// budget does not hold one more set of partial sums.
void BuildNormalEquations(const TunableModel& model, const Dataset& data, const Eigen::VectorXd& weights,
                          Eigen::MatrixXd* gram, Eigen::VectorXd* rhs, int threads) {
  const int rules = model.ParameterBlockSize(ParameterBlock::kConsequents), n = data.num_samples();
  const int chunks = (n + kNormalEquationsChunk - 1) / kNormalEquationsChunk;
  int workers = WorkerCount(chunks, threads);
  const double budget = std::min(AvailableMemoryBytes(), MemoryLimitBytes());
  while (workers > 1 && NormalEquationsBytes(model, n, workers) > budget) --workers;
  RequireMemory(NormalEquationsBytes(model, n, workers),
                "the normal equations of " + std::to_string(rules) + " consequents",
                kNormalEquationsAdvice);
  constexpr int kBlock = 256;  // samples per GEMM block
  rhs->setZero(rules);
  // Per chunk: its samples that are not separable (in sample order), concatenated in chunk order below.
  std::vector<std::vector<int>> chunk_fallback(chunks);
  std::vector<int> fallback;  // samples that are not separable
  // Each worker's chunk: factors, partial sums S and Phi' W y, GEMM blocks.
  struct Partial {
    FactoredRegressors basis;
    bool factored = false;
    Eigen::MatrixXd sums, rhs_sums, lhs_block, rhs_block, tail_block, first_block;
    std::vector<double> packed;
  };
  std::vector<Partial> partials(workers);
  Eigen::MatrixXd sums, rhs_sums;  // S and the rhs sums (l = a0 * tail + t) of every chunk
  bool any_factored = false;
  std::vector<int> sizes, offsets, packed_sizes, packed_offsets, left_sizes;
  int inputs = 0, packed_total = 0, left = 1, right = 1, first = 1, tail = 1;
  auto shape = [&](const FactoredRegressors& basis) {  // the sizes of S, from the first factored chunk
    sizes = basis.sizes;
    offsets = basis.offsets;
    inputs = static_cast<int>(sizes.size());
    packed_sizes.assign(inputs, 0);
    packed_offsets.assign(inputs, 0);
    packed_total = 0;
    for (int j = 0; j < inputs; ++j) {
      packed_sizes[j] = sizes[j] * (sizes[j] + 1) / 2;
      packed_offsets[j] = packed_total;
      packed_total += packed_sizes[j];
    }
    right = packed_sizes[inputs - 1];
    left_sizes.assign(packed_sizes.begin(), packed_sizes.end() - 1);
    left = 1;
    for (int j = 0; j + 1 < inputs; ++j) left *= packed_sizes[j];
    first = sizes[0];
    tail = rules / first;
  };
  {
    // The shape of the factors, from the model (RegressorFactors of no rows).
    FactoredRegressors probe;
    if (model.RegressorFactors(data.inputs.topRows(0), &probe)) {
      any_factored = true;
      shape(probe);
      sums.setZero(left, right);
      rhs_sums.setZero(tail, first);
    }
  }
  auto work = [&](int c, int worker) {
    Partial& p = partials[worker];
    const int begin = c * kNormalEquationsChunk, count = std::min(kNormalEquationsChunk, n - begin);
    std::vector<int>& chunk_fallback_samples = chunk_fallback[c];
    p.factored = any_factored && model.RegressorFactors(data.inputs.middleRows(begin, count), &p.basis);
    if (!p.factored) {
      for (int k = begin; k < begin + count; ++k) chunk_fallback_samples.push_back(k);
      return;
    }
    if (p.sums.size() == 0) {
      p.lhs_block.resize(left, kBlock);
      p.rhs_block.resize(right, kBlock);
      p.tail_block.resize(tail, kBlock);
      p.first_block.resize(first, kBlock);
      p.packed.resize(packed_total);
    }
    p.sums.setZero(left, right);
    p.rhs_sums.setZero(tail, first);
    int m = 0;
    auto flush = [&] {
      if (m == 0) return;
      p.sums.noalias() += p.lhs_block.leftCols(m) * p.rhs_block.leftCols(m).transpose();
      p.rhs_sums.noalias() += p.tail_block.leftCols(m) * p.first_block.leftCols(m).transpose();
      m = 0;
    };
    for (int i = 0; i < count; ++i) {
      const int k = begin + i;
      const double* mu = p.basis.factored[i] ? &p.basis.factors(i, 0) : nullptr;
      if (mu == nullptr) {
        chunk_fallback_samples.push_back(k);
        continue;
      }
      const double w = weights.size() ? weights[k] : 1.0;
      for (int j = 0; j < inputs; ++j) PackedOuter(mu + offsets[j], sizes[j], &p.packed[packed_offsets[j]]);
      if (inputs == 1) {
        p.lhs_block(0, m) = w;
      } else {
        internal::KroneckerProduct(p.packed.data(), left_sizes, packed_offsets, 0, p.lhs_block.col(m).data());
        p.lhs_block.col(m) *= w;
      }
      std::copy(&p.packed[packed_offsets[inputs - 1]],
                &p.packed[packed_offsets[inputs - 1]] + right,
                p.rhs_block.col(m).data());
      if (inputs == 1) {
        p.tail_block(0, m) = 1.0;
      } else {
        internal::KroneckerProduct(mu, sizes, offsets, 1, p.tail_block.col(m).data());
      }
      const double wy = w * data.outputs[k];
      for (int a = 0; a < first; ++a) p.first_block(a, m) = wy * mu[a];
      if (++m == kBlock) flush();
    }
    flush();
  };
  auto commit = [&](int, int worker) {
    const Partial& p = partials[worker];
    if (!p.factored) return;
    sums += p.sums;
    rhs_sums += p.rhs_sums;
  };
  ParallelForInOrder(chunks, workers, work, commit);
  partials.clear();
  for (const std::vector<int>& samples : chunk_fallback)
    fallback.insert(fallback.end(), samples.begin(), samples.end());
  if (any_factored) {
    // Scatter S into the lower triangle: rule l has set index digits[l][j] in input j.
    std::vector<int> digits(static_cast<size_t>(rules) * inputs);
    for (int l = 0; l < rules; ++l) {
      int rest = l;
      for (int j = inputs - 1; j >= 0; --j) {
        digits[static_cast<size_t>(l) * inputs + j] = rest % sizes[j];
        rest /= sizes[j];
      }
    }
    // Column after column on the threads (each writes its own column, 0 above the diagonal).
    gram->resize(rules, rules);
    ParallelFor(rules, workers, [&](int c) {
      const int* dc = &digits[static_cast<size_t>(c) * inputs];
      double* column = gram->col(c).data();
      std::fill(column, column + c, 0.0);
      for (int r = c; r < rules; ++r) {
        const int* dr = &digits[static_cast<size_t>(r) * inputs];
        int row = 0;
        for (int j = 0; j + 1 < inputs; ++j) {
          row = row * packed_sizes[j] + Packed(std::min(dr[j], dc[j]), std::max(dr[j], dc[j]));
        }
        const int last = inputs - 1;
        column[r] = sums(row, Packed(std::min(dr[last], dc[last]), std::max(dr[last], dc[last])));
      }
    });
    *rhs = Eigen::Map<const Eigen::VectorXd>(rhs_sums.data(), rules);
  } else {
    gram->setZero(rules, rules);
  }
  // Samples that are not separable: rank updates of blocks of phi (columns = samples). The blocks hold
  // at most 8192 values (at least 16 samples), so that Eigen's packing buffers of the rank update stay
  // on the stack instead of a heap allocation (and its page faults) per block.
  const int fallback_block = std::clamp(8192 / std::max(1, rules), 16, kBlock);
  Eigen::MatrixXd block(rules, fallback_block);
  Eigen::VectorXd targets(fallback_block), phi(rules);
  for (size_t begin = 0; begin < fallback.size(); begin += fallback_block) {
    const int m = static_cast<int>(std::min<size_t>(fallback_block, fallback.size() - begin));
    for (int i = 0; i < m; ++i) {
      const int k = fallback[begin + i];
      model.Regressor(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), &phi);
      block.col(i) = phi;
      const double w = weights.size() ? std::sqrt(weights[k]) : 1.0;
      block.col(i) *= w;
      targets[i] = w * data.outputs[k];
    }
    gram->selfadjointView<Eigen::Lower>().rankUpdate(block.leftCols(m));  // Phi' W Phi
    rhs->noalias() += block.leftCols(m) * targets.head(m);
  }
  *gram /= n;
  *rhs /= n;
}

// Solves (gram + lambda I) omega = rhs + lambda omega_ref (gram: lower triangle; changed).
bool SolveRegularized(Eigen::MatrixXd* gram, Eigen::VectorXd rhs, double lambda,
                      const Eigen::VectorXd& omega_ref, Eigen::VectorXd* omega) {
  gram->diagonal().array() += lambda;
  rhs += lambda * omega_ref;
  {
    // Its own scope: the LLT factor is released before an LDLT factor is made (NormalEquationsBytes).
    const Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(*gram);
    if (llt.info() == Eigen::Success) {
      *omega = llt.solve(rhs);
      return omega->allFinite();
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd, Eigen::Lower> ldlt(*gram);
  if (ldlt.info() != Eigen::Success) return false;
  *omega = ldlt.solve(rhs);
  return omega->allFinite();
}
}  // namespace

double DenseNormalEquationsBytes(double consequents) {
  const double rules = consequents;
  constexpr double kBlock = 256;
  double doubles = 2.0 * rules * rules + 4.0 * rules;  // gram, its LLT or LDLT factor, rhs
  const double ints = rules;                           // the fallback sample list (at most one per sample)
  doubles += kBlock * (rules + 1) + rules;             // the blocks of the samples that are not separable
  return internal::Doubles(doubles) + 4.0 * ints;
}

double NormalEquationsBytes(const TunableModel& model, int samples, int workers) {
  const double rules = model.ParameterBlockSize(ParameterBlock::kConsequents), n = samples;
  constexpr double kBlock = 256;
  const double chunk = std::min<double>(n, kNormalEquationsChunk);
  workers = std::max(1, workers);
  double doubles = 0.0, ints = 0.0;  // besides DenseNormalEquationsBytes
  const auto* grid = dynamic_cast<const FuzzySystem*>(&model);
  if (grid != nullptr && grid->t_norm() == TNorm::kProduct) {
    double total = 0.0, left = 1.0, right = 1.0;
    const int inputs = grid->num_inputs();
    for (int j = 0; j < inputs; ++j) {
      const double s = grid->input(j).size();
      total += s;
      if (j + 1 < inputs) left *= s * (s + 1) / 2;
      if (j + 1 == inputs) right = s * (s + 1) / 2;
    }
    const double first = grid->input(0).size();
    doubles += left * right + rules;  // S and the rhs sums
    // Per worker: the factors of its chunk, the packed scratch, its partial sums and GEMM blocks.
    doubles += workers * (chunk * total + 2.0 * total + left * right + rules +
                          kBlock * (left + right + rules / first + first));
    ints += rules * inputs + workers * chunk;  // the set digits of every rule, `factored`
  }
  return DenseNormalEquationsBytes(rules) + internal::Doubles(doubles) + 4.0 * ints;
}

bool SolveConclusionsNormalEquations(const TunableModel& model, const Dataset& data,
                                     const Eigen::VectorXd& weights, double lambda,
                                     const Eigen::VectorXd& omega_ref, Eigen::VectorXd* omega, int threads) {
  Eigen::MatrixXd gram;
  Eigen::VectorXd rhs;
  BuildNormalEquations(model, data, weights, &gram, &rhs, threads);
  return SolveRegularized(&gram, std::move(rhs), lambda, omega_ref, omega);
}

namespace {
// The solver `options` choose for `rules` rules (never kAuto).
NormalEquationsSolver ChosenSolver(const NormalEquationsOptions& options, int rules) {
  if (options.solver != NormalEquationsSolver::kAuto) return options.solver;
  if (options.basis_truncation == 0.0) return NormalEquationsSolver::kDense;
  return rules <= kSparseCholeskyMaxRules ? NormalEquationsSolver::kSparseCholesky
                                          : NormalEquationsSolver::kConjugateGradient;
}

// Whether the solve goes through the sparse rows of the truncated basis (every solver but the dense
// Kronecker assembly of tau = 0).
bool UsesSparseRows(const NormalEquationsOptions& options, int rules) {
  return options.basis_truncation > 0.0 || ChosenSolver(options, rules) != NormalEquationsSolver::kDense;
}

// Solves the regularised system of the sparse rows `phi` (of `model` at data.inputs) with `solver` (not
// kAuto); omega holds the start of cg on entry. cg is preconditioned by the Kronecker product of the
// per-input Gram matrices where the model is separable, else by the diagonal; its products run on
// `threads` threads (the same omega for every thread count).
bool SolveSparseRows(const internal::SparseRegressors& phi, const TunableModel& model, const Dataset& data,
                     const Eigen::VectorXd& weights, double lambda, const Eigen::VectorXd& omega_ref,
                     const NormalEquationsOptions& options, NormalEquationsSolver solver,
                     Eigen::VectorXd* omega, NormalEquationsSummary* summary, int threads) {
  summary->solver = solver;
  summary->nonzeros = phi.nonzeros();
  summary->max_dropped_fraction = phi.max_dropped_fraction;
  if (solver == NormalEquationsSolver::kConjugateGradient) {
    internal::KroneckerPreconditioner kronecker;
    const bool separable =
        kronecker.Build(model, data, weights, lambda, internal::NormalDiagonal(phi, weights, lambda));
    const internal::ConjugateGradientResult cg = internal::SolveByConjugateGradients(
        phi, weights, data.outputs, lambda, omega_ref, options.cg_tolerance, options.cg_max_iterations,
        separable ? &kronecker : nullptr, omega, threads);
    summary->cg_iterations = cg.iterations;
    summary->cg_relative_residual = cg.relative_residual;
    summary->cg_converged = cg.converged;
    return omega->allFinite();
  }
  const Eigen::VectorXd rhs = internal::SparseRightHandSide(phi, weights, data.outputs);
  if (solver == NormalEquationsSolver::kDense) {
    Eigen::MatrixXd dense(internal::SparseGram(phi, weights, 0.0));
    return SolveRegularized(&dense, rhs, lambda, omega_ref, omega);
  }
  const Eigen::SparseMatrix<double> gram = internal::SparseGram(phi, weights, lambda);
  const Eigen::VectorXd b = rhs + lambda * omega_ref;
  {
    const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(gram);
    if (llt.info() == Eigen::Success) {
      *omega = llt.solve(b);
      return omega->allFinite();
    }
  }
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(gram);
  if (ldlt.info() != Eigen::Success) return false;
  *omega = ldlt.solve(b);
  return omega->allFinite();
}

// What the sparse rows (`rows`, MeasureSparseRegressors) and the chosen sparse solver allocate at their
// peak [bytes]. `sets` the sets of all inputs, `workers` the threads of cg's products. E entries of Phi,
// G <= min(R^2, rows.pairs) nonzeros of the Gram matrix, L <= R (R + 1) / 2 of its Cholesky factor, 12
// bytes per entry (value and index). The rows and what their build allocated (which the allocator may
// keep) are counted throughout; besides them, the larger of the phases:
//  - SparseGram: A's values and column starts (8 E + 4 N), its copy by rows (12 E), the product and
//    its copy (24 G);
//  - the dense solve: the Gram matrix and its dense copy, twice (SolveRegularized);
//  - the sparse Cholesky (Eigen's SimplicialLLT, AMD ordering): the Gram matrix, and besides it at most
//    52 G + 12 L (its symmetric copies for the ordering and AMD's pattern, then the permuted upper
//    triangle and the factor; measured on banded and dense patterns);
//  - cg: b, the diagonal, r, z, p, q, omega, a partial sum per worker; the preconditioner's factors,
//    eigenvalues, scales and work.
double SparseRowsBytes(const internal::SparseRegressorsSize& rows, double samples, double rules, double sets,
                       NormalEquationsSolver solver, int workers) {
  if (solver == NormalEquationsSolver::kConjugateGradient)
    return rows.bytes + rows.build_bytes + internal::Doubles((10.0 + workers) * rules + samples * sets);
  const double entries = static_cast<double>(rows.entries);
  const double gram = std::min(rules * rules, rows.pairs), factor = rules * (rules + 1.0) / 2.0;
  const double product = 20.0 * entries + 4.0 * samples + 24.0 * gram;
  const double solve = solver == NormalEquationsSolver::kDense
                           ? 12.0 * gram + internal::Doubles(2.0 * rules * rules)
                           : 64.0 * gram + 12.0 * factor;
  return rows.bytes + rows.build_bytes + std::max(product, solve) + internal::Doubles(4.0 * rules);
}
}  // namespace

bool SolveConclusionsNormalEquations(const TunableModel& model, const Dataset& data,
                                     const Eigen::VectorXd& weights, double lambda,
                                     const Eigen::VectorXd& omega_ref, const NormalEquationsOptions& options,
                                     Eigen::VectorXd* omega, NormalEquationsSummary* summary) {
  NormalEquationsSummary local;
  if (summary == nullptr) summary = &local;
  *summary = NormalEquationsSummary();
  const int rules = model.ParameterBlockSize(ParameterBlock::kConsequents);
  if (!UsesSparseRows(options, rules)) {
    summary->solver = NormalEquationsSolver::kDense;
    return SolveConclusionsNormalEquations(model, data, weights, lambda, omega_ref, omega);
  }
  const auto* grid = dynamic_cast<const FuzzySystem*>(&model);
  if (grid == nullptr) {
    summary->solver = NormalEquationsSolver::kAuto;
    return false;
  }
  internal::SparseRegressors phi;
  const NormalEquationsSolver solver = ChosenSolver(options, rules);
  internal::BuildSparseRegressors(*grid, data, options.basis_truncation, &phi, 1,
                                  solver == NormalEquationsSolver::kConjugateGradient);
  *omega = model.Consequents();
  return SolveSparseRows(phi, model, data, weights, lambda, omega_ref, options, solver, omega, summary, 1) &&
         summary->cg_converged;
}

double MeanBasisEnergy(const TunableModel& model, const Dataset& data) {
  const int size = model.ParameterBlockSize(ParameterBlock::kConsequents);
  Eigen::VectorXd phi(size);
  double sum = 0.0;
  for (int k = 0; k < data.num_samples(); ++k) {
    model.Regressor(std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), &phi);
    sum += phi.squaredNorm();
  }
  return sum / (static_cast<double>(data.num_samples()) * size);
}

void ConclusionsNormalEquations(const TunableModel& model, const Dataset& data,
                                const Eigen::VectorXd& weights, Eigen::MatrixXd* gram, Eigen::VectorXd* rhs,
                                int threads) {
  BuildNormalEquations(model, data, weights, gram, rhs, threads);
}

namespace {
// IRLS weight rho'(r^2) for the robust losses (Ceres' HuberLoss / CauchyLoss conventions).
double RobustWeight(RobustLoss loss, double scale, double r) {
  const double a = std::abs(r) / scale;
  switch (loss) {
    case RobustLoss::kHuber: return a <= 1.0 ? 1.0 : 1.0 / a;
    case RobustLoss::kCauchy: return 1.0 / (1.0 + a * a);
    case RobustLoss::kNone: return 1.0;
  }
  return 1.0;
}
}  // namespace

LearnerSpecs LsConclusionsLearner::specs() const {
  LearnerSpecs s;
  s.tunes_conclusions = true;
  s.iteration_unit = "solves";
  return s;
}

MemoryEstimate LsConclusionsLearner::EstimateMemory(const Dataset& data, const TunableModel& model) const {
  const int rules = model.ParameterBlockSize(ParameterBlock::kConsequents);
  MemoryEstimate estimate;
  const double common = 2.0 * internal::ModelBytes(model) + internal::Doubles(5.0 * data.num_samples() + 3.0 * rules);
  const auto* grid = dynamic_cast<const FuzzySystem*>(&model);
  if (grid != nullptr && UsesSparseRows(options_, rules)) {
    const NormalEquationsSolver solver = ChosenSolver(options_, rules);
    const internal::SparseRegressorsSize rows = internal::MeasureSparseRegressors(
        *grid, data, options_.basis_truncation, solver == NormalEquationsSolver::kConjugateGradient);
    const double entries = static_cast<double>(rows.entries);
    double sets = 0.0;
    for (const Partition& p : grid->inputs()) sets += p.size();
    estimate.bytes = SparseRowsBytes(rows, data.num_samples(), rules, sets, solver, ResolveJobs(0)) + common;
    estimate.what = "the sparse normal equations (" + std::string(ToString(solver)) + ", " +
                    std::to_string(static_cast<long long>(entries)) + " regressor entries) of " +
                    std::to_string(rules) + " conclusions";
    estimate.advice = "raise ls_conclusions.basis_truncation, or use solver cg, fewer sets per input or gd";
    return estimate;
  }
  estimate.bytes = NormalEquationsBytes(model, data.num_samples()) + common;
  estimate.what = "the dense normal equations of " + std::to_string(rules) + " conclusions";
  estimate.advice = std::string(kNormalEquationsAdvice) +
                    (grid != nullptr ? ", or sparse normal equations of a truncated basis "
                                       "(ls_conclusions.basis_truncation=1e-2, see nfdrive learners --describe "
                                       "ls_conclusions)"
                                     : "");
  return estimate;
}

void LsConclusionsLearner::FitImpl(const Dataset& data, TunableModel* fuzzy, const FitContext& context,
                                   LearnerSummary* summary) {
  TunableModel& model = *fuzzy;
  const int size = model.ParameterBlockSize(ParameterBlock::kConsequents);
  summary->num_parameters_tuned = size;
  const Eigen::VectorXd reference =
      options_.regularize_to == RegularizationTarget::kZero ? Eigen::VectorXd::Zero(size) : model.Consequents();
  const int iterations = options_.loss == RobustLoss::kNone ? 1 : options_.max_iterations;
  Eigen::VectorXd weights, omega, rhs;
  Eigen::MatrixXd gram;
  double lambda = 0.0;  // regularization * MeanBasisEnergy = the mean diagonal of the unweighted gram
  const std::unique_ptr<TunableModel> trial = model.Clone();
  Eigen::VectorXd predictions(data.num_samples());
  // The sparse path: the rows of the truncated basis, built once (the premises do not change).
  const bool sparse = UsesSparseRows(options_, size);
  const NormalEquationsSolver solver = ChosenSolver(options_, size);
  internal::SparseRegressors rows;
  NormalEquationsSummary solve;
  if (sparse) {
    internal::BuildSparseRegressors(RequireGridModel(trial.get(), name()), data, options_.basis_truncation, &rows,
                                    context.threads(), solver == NormalEquationsSolver::kConjugateGradient);
  }
  summary->termination_type =
      iterations == 1 ? TerminationType::kConvergence : TerminationType::kNoConvergence;
  summary->message = iterations == 1 ? "normal equations solved" : "IRLS iteration budget reached";
  for (int it = 1; it <= iterations; ++it) {
    bool solved = false;
    if (sparse) {
      if (it == 1) lambda = options_.regularization * internal::SparseMeanDiagonal(rows);
      omega = trial->Consequents();  // cg's start
      solved = SolveSparseRows(rows, *trial, data, weights, lambda, reference, options_, solver, &omega, &solve,
                               context.threads());
    } else {
      BuildNormalEquations(*trial, data, weights, &gram, &rhs, context.threads());
      if (it == 1) lambda = options_.regularization * gram.diagonal().mean();
      solved = SolveRegularized(&gram, std::move(rhs), lambda, reference, &omega);
    }
    if (!solved) {
      summary->termination_type = TerminationType::kFailure;
      summary->message = "singular normal equations (rules without data and regularization = 0)";
      return;
    }
    const Eigen::VectorXd previous = trial->Consequents();
    trial->SetParameterBlock(ParameterBlock::kConsequents, omega);
    ParallelOutputBatch(*trial, data.inputs, predictions, context.threads());
    const Eigen::VectorXd residuals = predictions - data.outputs;
    const double cost = 0.5 * residuals.squaredNorm() / data.num_samples();
    summary->cost_history.push_back(cost);
    summary->iterations = it;
    if (context.Notify(IterationInfo{it, cost, 0.0, trial.get()})) {
      summary->termination_type = TerminationType::kUserSuccess;
      summary->message = "stopped by a callback";
      break;
    }
    if (iterations > 1) {
      if (it > 1 && (omega - previous).norm() <= 1e-10 * (1.0 + omega.norm())) {
        summary->termination_type = TerminationType::kConvergence;
        summary->message = "IRLS converged";
        break;
      }
      weights.resize(data.num_samples());
      for (int k = 0; k < data.num_samples(); ++k) {
        weights[k] = RobustWeight(options_.loss, options_.loss_scale, residuals[k]);
      }
    }
  }
  if (sparse) {
    char detail[256];
    std::snprintf(detail, sizeof(detail), "; %s, %lld regressor entries (%.3g per sample), max row eps %.3g",
                  ToString(solve.solver).c_str(), solve.nonzeros,
                  static_cast<double>(solve.nonzeros) / data.num_samples(), solve.max_dropped_fraction);
    summary->message += detail;
    if (solve.solver == NormalEquationsSolver::kConjugateGradient) {
      std::snprintf(detail, sizeof(detail), "; cg %d iterations, relative residual %.3g", solve.cg_iterations,
                    solve.cg_relative_residual);
      summary->message += detail;
      if (!solve.cg_converged) {
        summary->termination_type = TerminationType::kNoConvergence;
        summary->message += " (cg_max_iterations reached before cg_tolerance)";
      }
    }
  }
  model.SetParameterBlock(ParameterBlock::kConsequents, trial->Consequents());
}

LearnerSpecs LsWidthsLearner::specs() const {
  LearnerSpecs s;
  s.tunes_conclusions = true;
  s.tunes_widths = true;
  s.tunes_centers = options_.tune_centers;
  s.gaussian_sets_only = true;
  s.iteration_unit = "solver iterations";
  return s;
}

namespace {
// 0.5 * lambda * |omega - ref|^2 as residuals sqrt(lambda) (omega - ref).
class TikhonovCost : public ceres::CostFunction {
 public:
  TikhonovCost(Eigen::VectorXd reference, double lambda)
      : reference_(std::move(reference)), root_(std::sqrt(lambda)) {
    set_num_residuals(static_cast<int>(reference_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(reference_.size()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Index r = reference_.size();
    for (Eigen::Index l = 0; l < r; ++l) residuals[l] = root_ * (parameters[0][l] - reference_[l]);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> j(
          jacobians[0], r, r);
      j.setZero();
      j.diagonal().setConstant(root_);
    }
    return true;
  }

 private:
  Eigen::VectorXd reference_;
  double root_;
};
}  // namespace

MemoryEstimate LsWidthsLearner::EstimateMemory(const Dataset& data, const TunableModel& model) const {
  const double n = data.num_samples();
  const double parameters = static_cast<double>(model.ParameterBlockSize(ParameterBlock::kConsequents)) +
                            model.ParameterBlockSize(ParameterBlock::kWidths) +
                            (options_.tune_centers ? model.ParameterBlockSize(ParameterBlock::kCenters) : 0);
  const bool robust = options_.loss != RobustLoss::kNone;
  MemoryEstimate estimate;
  if (robust) {
    // One residual block per sample: Ceres' dense Jacobian (N x P), normal matrix and factor.
    estimate.bytes = internal::CeresDenseNormalBytes(n, parameters, 1.0) + 2.0 * internal::ModelBytes(model) +
                     internal::Doubles(2.0 * n) + 256.0 * n;
    estimate.what = "the dense Jacobian (" + std::to_string(data.num_samples()) + " x " +
                    std::to_string(static_cast<long long>(parameters)) +
                    ") and normal equations of the Ceres problem";
  } else {
    // CompressedResiduals: the Gauss-Newton matrix and its factor, Ceres' (P + 1) x P Jacobian (with the
    // Tikhonov term; counted as 2P + 1 rows), its normal matrix and factor, the normal equations of the
    // conclusions, the rows of a pass (factors, Y and the premise gradients of every sample).
    const double rows = model.ParameterBlockSize(ParameterBlock::kWidths) + model.num_inputs() + 2.0 +
                        parameters - model.ParameterBlockSize(ParameterBlock::kConsequents);
    estimate.bytes = internal::Doubles(6.0 * parameters * parameters) + NormalEquationsBytes(model, n) +
                     2.0 * internal::ModelBytes(model) + internal::Doubles(2.0 * n) +
                     internal::Doubles(rows * n);
    estimate.what = "the Gauss-Newton matrix (" + std::to_string(static_cast<long long>(parameters)) + " x " +
                    std::to_string(static_cast<long long>(parameters)) + ") of the Ceres problem";
  }
  estimate.advice = "use fewer sets per input or fewer samples, or ls_conclusions or gd (conclusions only)";
  return estimate;
}

void LsWidthsLearner::FitImpl(const Dataset& data, TunableModel* fuzzy, const FitContext& context,
                              LearnerSummary* summary) {
  TunableModel& model = *fuzzy;
  const int n = data.num_samples();
  const Eigen::VectorXd& consequents = model.Consequents();
  std::vector<double> omega(consequents.data(), consequents.data() + consequents.size());
  const Eigen::VectorXd start_widths = model.GetParameterBlock(ParameterBlock::kWidths),
                        start_centers = model.GetParameterBlock(ParameterBlock::kCenters);
  std::vector<double> widths(start_widths.data(), start_widths.data() + start_widths.size()),
      centers(start_centers.data(), start_centers.data() + start_centers.size());
  ceres::Problem::Options problem_options;
  // Ceres applies a loss to the squared norm of a whole residual block: with a robust loss every sample
  // is its own block (all sharing one working model), otherwise one CompressedResiduals for all samples.
  const bool robust = options_.loss != RobustLoss::kNone;
  const std::unique_ptr<TunableModel> work = model.Clone();
  std::vector<ParameterBlock> parameter_blocks = {ParameterBlock::kConsequents, ParameterBlock::kWidths};
  std::vector<double*> blocks = {omega.data(), widths.data()};
  if (options_.tune_centers) {
    parameter_blocks.push_back(ParameterBlock::kCenters);
    blocks.push_back(centers.data());
  }
  ceres::LossFunction* loss = nullptr;
  // Residuals are scaled by 1/sqrt(N); the robust scale is scaled likewise.
  const double scaled = options_.loss_scale / std::sqrt(static_cast<double>(n));
  if (options_.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(scaled);
  if (options_.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(scaled);
  if (loss != nullptr) problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  std::unique_ptr<ceres::LossFunction> owned_loss(loss);  // one loss shared by every block
  ceres::Problem problem(problem_options);
  const double lambda =
      options_.regularization > 0.0 ? options_.regularization * MeanBasisEnergy(model, data) : 0.0;
  const Eigen::VectorXd reference = options_.regularize_to == RegularizationTarget::kZero
                                        ? Eigen::VectorXd::Zero(consequents.size())
                                        : consequents;
  if (robust) {
    for (int k = 0; k < n; ++k) {
      problem.AddResidualBlock(
          new TunableModelResiduals(work.get(), &data, k, k + 1, parameter_blocks), loss, blocks);
    }
    if (lambda > 0.0) problem.AddResidualBlock(new TikhonovCost(reference, lambda), nullptr, omega.data());
  } else {
    // The Tikhonov term inside the square-root form: P + 1 rows for Ceres' linear solver, not P + 1 + R.
    auto* residuals = new CompressedResiduals(work.get(), &data, parameter_blocks, context.threads());
    if (lambda > 0.0) residuals->SetConsequentPrior(lambda, reference);
    problem.AddResidualBlock(residuals, nullptr, blocks);
  }
  const std::vector<PremiseScale> scales = model.PremiseScales();
  for (int index = 0; index < static_cast<int>(scales.size()); ++index) {
    const PremiseScale& scale = scales[index];
    problem.SetParameterLowerBound(widths.data(), index, options_.min_width_fraction * scale.spacing);
    if (options_.tune_centers) {
      problem.SetParameterLowerBound(centers.data(), index, scale.lo);
      problem.SetParameterUpperBound(centers.data(), index, scale.hi);
    }
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.max_solver_time_in_seconds = options_.max_seconds;
  solver_options.function_tolerance = options_.function_tolerance;
  solver_options.num_threads = 1;  // the residuals share one working model
  solver_options.logging_type = ceres::SILENT;
  bool stopped = false;
  internal::CeresIterationBridge bridge(&context, 1.0, &summary->cost_history, &stopped);
  solver_options.callbacks.push_back(&bridge);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);
  summary->iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary->num_parameters_tuned =
      static_cast<int>(omega.size() + widths.size() + (options_.tune_centers ? centers.size() : 0));
  summary->message = "ceres: " + ceres_summary.message;
  if (!ceres_summary.IsSolutionUsable()) {
    summary->termination_type = TerminationType::kFailure;
    return;
  }
  const std::unique_ptr<TunableModel> trial = model.Clone();
  if (!WriteParameterBlocks(blocks.data(), parameter_blocks, trial.get())) {
    summary->termination_type = TerminationType::kFailure;
    summary->message += "; the solution is not a valid partition";
    return;
  }
  for (ParameterBlock block : {ParameterBlock::kConsequents, ParameterBlock::kWidths, ParameterBlock::kCenters})
    model.SetParameterBlock(block, trial->GetParameterBlock(block));
  summary->termination_type = stopped ? TerminationType::kUserSuccess
                              : ceres_summary.termination_type == ceres::CONVERGENCE
                                  ? TerminationType::kConvergence
                                  : TerminationType::kNoConvergence;
}

}  // namespace nf
