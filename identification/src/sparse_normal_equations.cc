// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (_mm512_undefined_pd).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"  // the same, in the dot products of fixed-size vectors
#include "sparse_normal_equations.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "nf/core/basis_truncation.h"
#include "nf/core/check.h"
#include "nf/core/parallel.h"

namespace nf::internal {

namespace {
// Rows [c kSparseRowChunk, (c + 1) kSparseRowChunk) of n.
int ChunkBegin(int c) { return c * kSparseRowChunk; }
int ChunkEnd(int c, int n) { return std::min(n, (c + 1) * kSparseRowChunk); }
int Chunks(int n) { return (n + kSparseRowChunk - 1) / kSparseRowChunk; }
int Rows(const SparseRegressors& phi) { return static_cast<int>(phi.row_start.size()) - 1; }

// The rows of one chunk, appended to the regressors in chunk order.
struct ChunkRows {
  std::vector<std::int64_t> lengths;  // entries (compressed rows) or groups (blocks) of each row
  std::vector<int> rules;             // rules (compressed rows) or bases (blocks)
  std::vector<double> phi, suffix;    // phi~ or weights; the block layout's suffixes
  std::int64_t entries = 0;
  double max_dropped_fraction = 0.0;
  void Clear() {
    lengths.clear();
    rules.clear();
    phi.clear();
    suffix.clear();
    entries = 0;
    max_dropped_fraction = 0.0;
  }
};

// The product of row k's kept set counts over its first `inputs` inputs (1 for a fallback row): its
// kept rules (inputs = num_inputs) or its groups in the block layout (the leading inputs).
double KeptProduct(const std::vector<int>& counts, const std::vector<char>& fallback, int m, int k,
                   int inputs) {
  double product = 1.0;
  if (!fallback[k]) {
    for (int j = 0; j < inputs; ++j) product *= counts[static_cast<std::size_t>(k) * m + j];
  }
  return product;
}

// The split of the block layout: the number of leading inputs whose trailing inputs' sets make a block
// of at most kMaxRegressorBlock rules, with the fewest vector operations (8 doubles each, plus 2 per
// group) over the rows' kept set counts `counts` (num_inputs per row; a fallback row is one group).
struct Split {
  int leading = 0;      // the leading inputs
  double groups = 0.0;  // the groups of all rows
};
Split ChooseLeadingInputs(const FuzzySystem& model, const std::vector<int>& counts,
                          const std::vector<char>& fallback) {
  const int m = model.num_inputs(), n = static_cast<int>(fallback.size());
  Split best{m, 0.0};
  double best_cost = 1e300;
  long long block = 1;
  for (int lead = m; lead >= 0; --lead) {
    if (lead < m) block *= model.input(lead).size();
    if (block > kMaxRegressorBlock) break;
    double groups = 0.0;
    for (int k = 0; k < n; ++k) groups += KeptProduct(counts, fallback, m, k, lead);
    const double cost = groups * (static_cast<double>((block + 7) / 8) + 2.0);
    if (cost < best_cost) {
      best_cost = cost;
      best = {lead, groups};
    }
  }
  return best;
}

// The rules per block when the first `lead` inputs lead.
int BlockSize(const FuzzySystem& model, int lead) {
  int block = 1;
  for (int j = lead; j < model.num_inputs(); ++j) block *= model.input(j).size();
  return block;
}

// Per row the kept sets of each input (num_inputs per row, 0 for a fallback row) and whether it falls back.
// `pairs` (if not null): per input j the pairs (a, b) of its sets kept in one row, n_j x n_j flags with
// the diagonal set, whose Kronecker product holds the Gram matrix's pattern.
void KeptCounts(const FuzzySystem& model, const Dataset& data, double tau, int threads,
                std::vector<int>* counts, std::vector<char>* fallback,
                std::vector<std::vector<char>>* pairs = nullptr) {
  const int n = data.num_samples(), m = model.num_inputs();
  counts->assign(static_cast<std::size_t>(n) * m, 0);
  fallback->assign(n, 0);
  std::vector<std::vector<std::vector<char>>> chunk_pairs(pairs != nullptr ? Chunks(n) : 0);
  ParallelFor(Chunks(n), threads, [&](int c) {
    FactoredBasisRow row;
    std::vector<std::vector<char>>* seen = pairs != nullptr ? &chunk_pairs[c] : nullptr;
    if (seen != nullptr) {
      for (int j = 0; j < m; ++j) seen->emplace_back(model.input(j).size() * model.input(j).size(), 0);
    }
    for (int k = ChunkBegin(c); k < ChunkEnd(c, n); ++k) {
      model.TruncatedFactors(
          std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), tau, &row);
      (*fallback)[k] = row.fallback_rule >= 0;
      if ((*fallback)[k]) continue;
      for (int j = 0, o = 0; j < m; o += row.counts[j], ++j) {
        (*counts)[static_cast<std::size_t>(k) * m + j] = row.counts[j];
        if (seen == nullptr) continue;
        const int sets = model.input(j).size();
        for (int a = 0; a < row.counts[j]; ++a) {
          for (int b = 0; b < row.counts[j]; ++b) (*seen)[j][row.sets[o + a] * sets + row.sets[o + b]] = 1;
        }
      }
    }
  });
  if (pairs == nullptr) return;
  pairs->assign(m, {});
  for (int j = 0; j < m; ++j) {
    const int sets = model.input(j).size();
    (*pairs)[j].assign(sets * sets, 0);
    for (int a = 0; a < sets; ++a) (*pairs)[j][a * sets + a] = 1;  // a fallback rule's own pair
    for (const auto& chunk : chunk_pairs) {
      for (int e = 0; e < sets * sets; ++e) (*pairs)[j][e] |= chunk[j][e];
    }
  }
}
}  // namespace

void BuildSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau, SparseRegressors* out,
                           int threads, bool blocks) {
  const int n = data.num_samples(), m = model.num_inputs(), chunks = Chunks(n);
  *out = SparseRegressors();
  out->num_rules = model.num_rules();
  out->row_start.assign(1, 0);
  out->row_start.reserve(n + 1);
  const auto x = [&](int k) {
    return std::span<const double>(data.inputs.row(k).data(), data.inputs.cols());
  };
  const bool blocked = blocks && model.t_norm() == TNorm::kProduct;
  std::vector<ChunkRows> partial(WorkerCount(chunks, threads));
  const auto append = [&](int, int worker) {
    const ChunkRows& chunk = partial[worker];
    std::vector<int>& rules = blocked ? out->base : out->rules;
    std::vector<double>& phi = blocked ? out->weight : out->phi;
    rules.insert(rules.end(), chunk.rules.begin(), chunk.rules.end());
    phi.insert(phi.end(), chunk.phi.begin(), chunk.phi.end());
    out->suffix.insert(out->suffix.end(), chunk.suffix.begin(), chunk.suffix.end());
    for (std::int64_t length : chunk.lengths) out->row_start.push_back(out->row_start.back() + length);
    out->entries += chunk.entries;
    out->max_dropped_fraction = std::max(out->max_dropped_fraction, chunk.max_dropped_fraction);
  };
  if (!blocked) {
    // The arrays are reserved at their size (MeasureSparseRegressors counts what it keeps).
    const std::int64_t entries = MeasureSparseRegressors(model, data, tau, false, threads).entries;
    out->rules.reserve(entries);
    out->phi.reserve(entries);
    ParallelForInOrder(
        chunks,
        threads,
        [&](int c, int worker) {
          ChunkRows& chunk = partial[worker];
          chunk.Clear();
          SparseBasisRow row;
          for (int k = ChunkBegin(c); k < ChunkEnd(c, n); ++k) {
            model.TruncatedBasis(x(k), tau, &row);
            chunk.rules.insert(chunk.rules.end(), row.rules.begin(), row.rules.end());
            chunk.phi.insert(chunk.phi.end(), row.phi.begin(), row.phi.end());
            chunk.lengths.push_back(static_cast<std::int64_t>(row.rules.size()));
            chunk.entries += static_cast<std::int64_t>(row.rules.size());
            chunk.max_dropped_fraction = std::max(chunk.max_dropped_fraction, row.dropped_fraction);
          }
        },
        append);
    return;
  }
  // Blocks: the kept set counts of every row first, to choose the split.
  std::vector<int> counts;
  std::vector<char> fallback;
  KeptCounts(model, data, tau, threads, &counts, &fallback);
  const Split split = ChooseLeadingInputs(model, counts, fallback);
  const int lead = split.leading;
  const int block = BlockSize(model, lead);
  out->base.reserve(static_cast<std::size_t>(split.groups));
  out->weight.reserve(static_cast<std::size_t>(split.groups));
  out->suffix.reserve(static_cast<std::size_t>(block) * n);
  std::vector<int> strides(m);  // rule strides, last input fastest
  for (int j = m - 1, stride = 1; j >= 0; stride *= model.input(j).size(), --j) strides[j] = stride;
  out->block_size = block;
  ParallelForInOrder(
      chunks,
      threads,
      [&](int c, int worker) {
        ChunkRows& chunk = partial[worker];
        chunk.Clear();
        FactoredBasisRow row;
        std::vector<int> index;
        std::vector<double> value;
        for (int k = ChunkBegin(c); k < ChunkEnd(c, n); ++k) {
          model.TruncatedFactors(x(k), tau, &row);
          const std::size_t suffix_at = chunk.suffix.size();
          chunk.suffix.resize(suffix_at + block, 0.0);
          chunk.lengths.push_back(1);
          if (row.fallback_rule >= 0) {
            chunk.rules.push_back(row.fallback_rule - row.fallback_rule % block);
            chunk.phi.push_back(1.0);
            chunk.suffix[suffix_at + row.fallback_rule % block] = 1.0;
            chunk.entries += 1;
            continue;
          }
          std::int64_t leading = 1, trailing = 1;
          for (int j = 0; j < m; ++j) (j < lead ? leading : trailing) *= row.counts[j];
          index.resize(static_cast<std::size_t>(std::max(leading, trailing)));
          value.resize(index.size());
          // The leading inputs' groups: their first rule and the product of their factors.
          index[0] = 0;
          value[0] = 1.0;
          int size = 1, o = 0;
          for (int j = 0; j < lead; o += row.counts[j], ++j) {
            size = ExpandSubGrid(row.sets.data() + o,
                                 row.values.data() + o,
                                 row.counts[j],
                                 strides[j],
                                 size,
                                 index.data(),
                                 value.data(),
                                 std::multiplies<double>());
          }
          chunk.rules.insert(chunk.rules.end(), index.begin(), index.begin() + size);
          chunk.phi.insert(chunk.phi.end(), value.begin(), value.begin() + size);
          chunk.lengths.back() = size;
          // The trailing inputs' Kronecker product, at its offsets within the block.
          index[0] = 0;
          value[0] = 1.0;
          size = 1;
          for (int j = lead; j < m; o += row.counts[j], ++j) {
            size = ExpandSubGrid(row.sets.data() + o,
                                 row.values.data() + o,
                                 row.counts[j],
                                 strides[j],
                                 size,
                                 index.data(),
                                 value.data(),
                                 std::multiplies<double>());
          }
          for (int t = 0; t < size; ++t) chunk.suffix[suffix_at + index[t]] = value[t];
          chunk.entries += leading * trailing;
          chunk.max_dropped_fraction = std::max(chunk.max_dropped_fraction, row.dropped_fraction);
        }
      },
      append);
}

SparseRegressorsSize MeasureSparseRegressors(const FuzzySystem& model, const Dataset& data, double tau,
                                             bool blocks, int threads) {
  const int n = data.num_samples(), m = model.num_inputs();
  const double chunk_rows = std::min(n, kSparseRowChunk);
  const double workers = WorkerCount(Chunks(n), threads);
  SparseRegressorsSize size;
  // A chunk's buffers grow by doubling: the old and the new one, at most 3 times the largest chunk.
  const auto chunk_buffers = [&](double per_row) { return 3.0 * workers * chunk_rows * per_row; };
  double largest = 1.0;  // the kept rules of the largest row
  if (model.t_norm() == TNorm::kProduct) {
    std::vector<int> counts;
    std::vector<char> fallback;
    std::vector<std::vector<char>> input_pairs;
    KeptCounts(model, data, tau, threads, &counts, &fallback, &input_pairs);
    double kronecker_pairs = 1.0;
    for (const auto& flags : input_pairs) kronecker_pairs *= std::count(flags.begin(), flags.end(), 1);
    for (int k = 0; k < n; ++k) {
      const double entries = KeptProduct(counts, fallback, m, k, m);
      size.entries += static_cast<std::int64_t>(entries);
      size.pairs += entries * entries;
      largest = std::max(largest, entries);
    }
    size.pairs = std::min(size.pairs, kronecker_pairs);
    size.build_bytes = 4.0 * n * m + n;  // the kept counts
    if (blocks) {
      const Split split = ChooseLeadingInputs(model, counts, fallback);
      const double block = BlockSize(model, split.leading);
      double most_groups = 1.0;
      for (int k = 0; k < n; ++k)
        most_groups = std::max(most_groups, KeptProduct(counts, fallback, m, k, split.leading));
      size.bytes = 12.0 * split.groups + 8.0 * block * n + 8.0 * (n + 1);
      size.build_bytes += chunk_buffers(12.0 * most_groups + 8.0 * block + 8.0);
      return size;
    }
  } else {
    std::vector<std::int64_t> chunk_entries(Chunks(n), 0), chunk_largest(Chunks(n), 1);
    std::vector<double> chunk_pairs(Chunks(n), 0.0);
    ParallelFor(Chunks(n), threads, [&](int c) {
      for (int k = ChunkBegin(c); k < ChunkEnd(c, n); ++k) {
        const std::int64_t entries = model.TruncatedRowSize(
            std::span<const double>(data.inputs.row(k).data(), data.inputs.cols()), tau);
        chunk_entries[c] += entries;
        chunk_pairs[c] += static_cast<double>(entries) * static_cast<double>(entries);
        chunk_largest[c] = std::max(chunk_largest[c], entries);
      }
    });
    for (int c = 0; c < Chunks(n); ++c) {
      size.entries += chunk_entries[c];
      size.pairs += chunk_pairs[c];
      largest = std::max(largest, static_cast<double>(chunk_largest[c]));
    }
  }
  // Compressed rows; besides the chunks, the rules and phi~ of one row (TruncatedBasis' SparseBasisRow)
  // per worker.
  size.bytes = 12.0 * static_cast<double>(size.entries) + 8.0 * (n + 1);
  size.build_bytes += chunk_buffers(12.0 * largest + 8.0) + 2.0 * workers * 12.0 * largest;
  return size;
}

namespace {
// The block layout's products, the first 8 F rules of each run by fixed-size Eigen vectors (explicitly
// vectorised, kept in registers; GCC's vectoriser turns the plain loop into gathers) and the other
// block_size - 8 F (< 8) one by one.
template <int F>
double BlockDot(const SparseRegressors& phi, int k, const double* v) {
  using Head = Eigen::Matrix<double, 8 * F, 1>;
  const int block = phi.block_size;
  const double* suffix = phi.suffix.data() + static_cast<std::size_t>(k) * block;
  Head acc = Head::Zero();
  double t = 0.0;
  for (std::int64_t g = phi.row_start[k]; g < phi.row_start[k + 1]; ++g) {
    const double w = phi.weight[g];
    const double* vb = v + phi.base[g];
    if constexpr (F > 0) acc.noalias() += w * Eigen::Map<const Head>(vb);
    double d = 0.0;
    for (int i = 8 * F; i < block; ++i) d += suffix[i] * vb[i];
    t += w * d;
  }
  if constexpr (F > 0) t += acc.dot(Eigen::Map<const Head>(suffix));
  return t;
}

template <int F>
void BlockAdd(const SparseRegressors& phi, int k, double t, bool squares, double* out) {
  using Head = Eigen::Matrix<double, 8 * F, 1>;
  const int block = phi.block_size;
  const double* suffix = phi.suffix.data() + static_cast<std::size_t>(k) * block;
  double scaled[kMaxRegressorBlock];
  for (int i = 0; i < block; ++i) scaled[i] = squares ? t * suffix[i] * suffix[i] : t * suffix[i];
  Head head;
  if constexpr (F > 0) head = Eigen::Map<const Head>(scaled);
  for (std::int64_t g = phi.row_start[k]; g < phi.row_start[k + 1]; ++g) {
    const double w = squares ? phi.weight[g] * phi.weight[g] : phi.weight[g];
    double* ob = out + phi.base[g];
    if constexpr (F > 0) Eigen::Map<Head>(ob) += w * head;
    for (int i = 8 * F; i < block; ++i) ob[i] += w * scaled[i];
  }
}

// Calls body.template operator()<F>() with F = block_size / 8 (0 ... kMaxRegressorBlock / 8).
template <typename Body>
auto WithFullVectors(int block, Body body) {
  static_assert(kMaxRegressorBlock == 64);
  switch (block / 8) {
    case 0:
      return body.template operator()<0>();
    case 1:
      return body.template operator()<1>();
    case 2:
      return body.template operator()<2>();
    case 3:
      return body.template operator()<3>();
    case 4:
      return body.template operator()<4>();
    case 5:
      return body.template operator()<5>();
    case 6:
      return body.template operator()<6>();
    case 7:
      return body.template operator()<7>();
    default:
      return body.template operator()<8>();
  }
}

// phi~_k . v
double RowDot(const SparseRegressors& phi, int k, const double* v) {
  if (phi.blocked()) {
    return WithFullVectors(phi.block_size, [&]<int F>() { return BlockDot<F>(phi, k, v); });
  }
  const int* rules = phi.rules.data();
  const double* values = phi.phi.data();
  double t = 0.0;
  for (std::int64_t e = phi.row_start[k]; e < phi.row_start[k + 1]; ++e) t += values[e] * v[rules[e]];
  return t;
}

// out += t phi~_k, or t phi~_k^2 (entry by entry) if `squares`.
void AddRow(const SparseRegressors& phi, int k, double t, bool squares, double* out) {
  if (phi.blocked()) {
    WithFullVectors(phi.block_size, [&]<int F>() { BlockAdd<F>(phi, k, t, squares, out); });
    return;
  }
  const int* rules = phi.rules.data();
  const double* values = phi.phi.data();
  const std::int64_t begin = phi.row_start[k], end = phi.row_start[k + 1];
  if (squares) {
    for (std::int64_t e = begin; e < end; ++e) out[rules[e]] += t * values[e] * values[e];
  } else {
    for (std::int64_t e = begin; e < end; ++e) out[rules[e]] += t * values[e];
  }
}

// |phi~_k|^2
double RowSquaredNorm(const SparseRegressors& phi, int k) {
  const std::int64_t begin = phi.row_start[k], end = phi.row_start[k + 1];
  double sum = 0.0;
  if (!phi.blocked()) {
    for (std::int64_t e = begin; e < end; ++e) sum += phi.phi[e] * phi.phi[e];
    return sum;
  }
  double suffix = 0.0;
  for (int i = 0; i < phi.block_size; ++i) {
    const double s = phi.suffix[static_cast<std::size_t>(k) * phi.block_size + i];
    suffix += s * s;
  }
  for (std::int64_t g = begin; g < end; ++g) sum += phi.weight[g] * phi.weight[g];
  return sum * suffix;
}
}  // namespace

Eigen::SparseMatrix<double> SparseGram(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                       double lambda) {
  NF_DEMAND(!phi.blocked());
  NF_DEMAND(phi.entries <= std::numeric_limits<int>::max());
  const int n = Rows(phi);
  // A = Phi' (W / N)^(1/2), R x N in compressed columns: column k is row k of Phi (its rules as they are,
  // increasing), scaled. Gram = A A' by Eigen's sparse product (which copies A by rows first).
  std::vector<int> outer(n + 1);
  for (int k = 0; k <= n; ++k) outer[k] = static_cast<int>(phi.row_start[k]);
  std::vector<double> values(phi.phi.size());
  for (int k = 0; k < n; ++k) {
    const double root = std::sqrt((weights.size() ? weights[k] : 1.0) / n);
    for (std::int64_t e = phi.row_start[k]; e < phi.row_start[k + 1]; ++e) values[e] = root * phi.phi[e];
  }
  Eigen::SparseMatrix<double> gram;
  {
    const Eigen::Map<const Eigen::SparseMatrix<double>> a(phi.num_rules,
                                                          n,
                                                          static_cast<Eigen::Index>(values.size()),
                                                          outer.data(),
                                                          phi.rules.data(),
                                                          values.data());
    gram = a * a.transpose();
  }
  std::vector<double>().swap(values);
  if (lambda == 0.0) return gram;
  // + lambda I in place where every diagonal entry is stored (every rule in some row), else by a sum.
  const auto diagonal = [&](int l) {
    Eigen::SparseMatrix<double>::InnerIterator it(gram, l);
    while (it && it.index() < l) ++it;
    return it;
  };
  bool full_diagonal = true;
  for (int l = 0; l < gram.outerSize() && full_diagonal; ++l) {
    const auto it = diagonal(l);
    full_diagonal = it && it.index() == l;
  }
  if (full_diagonal) {
    for (int l = 0; l < gram.outerSize(); ++l) diagonal(l).valueRef() += lambda;
    return gram;
  }
  Eigen::SparseMatrix<double> identity(phi.num_rules, phi.num_rules);
  identity.setIdentity();
  gram += lambda * identity;
  return gram;
}

Eigen::VectorXd SparseRightHandSide(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                    const Eigen::VectorXd& y) {
  const int n = Rows(phi);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(phi.num_rules);
  for (int k = 0; k < n; ++k)
    AddRow(phi, k, (weights.size() ? weights[k] : 1.0) * y[k] / n, false, rhs.data());
  return rhs;
}

double SparseMeanDiagonal(const SparseRegressors& phi) {
  double sum = 0.0;
  for (int k = 0; k < Rows(phi); ++k) sum += RowSquaredNorm(phi, k);
  return sum / (static_cast<double>(Rows(phi)) * phi.num_rules);
}

Eigen::VectorXd NormalDiagonal(const SparseRegressors& phi, const Eigen::VectorXd& weights, double lambda) {
  const int n = Rows(phi);
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(phi.num_rules, lambda);
  for (int k = 0; k < n; ++k) AddRow(phi, k, (weights.size() ? weights[k] : 1.0) / n, true, diagonal.data());
  return diagonal;
}

namespace {
// out = (Phi' W Phi / N + lambda I) v, the rows in chunks of kSparseRowChunk on `threads` threads, each
// chunk's Phi_c' W_c Phi_c v in its worker's `partial` (zeroed where written), added to out in chunk order.
void ApplyNormalMatrix(const SparseRegressors& phi, const Eigen::VectorXd& weights, double lambda,
                       const Eigen::VectorXd& v, Eigen::VectorXd* out, int threads,
                       std::vector<Eigen::VectorXd>* partial) {
  const int n = Rows(phi), chunks = Chunks(n);
  partial->resize(WorkerCount(chunks, threads));
  *out = lambda * v;
  ParallelForInOrder(
      chunks,
      threads,
      [&](int c, int worker) {
        Eigen::VectorXd& acc = (*partial)[worker];
        if (acc.size() != phi.num_rules) acc.setZero(phi.num_rules);
        for (int k = ChunkBegin(c); k < ChunkEnd(c, n); ++k) {
          const double t = RowDot(phi, k, v.data()) * (weights.size() ? weights[k] : 1.0) / n;
          AddRow(phi, k, t, false, acc.data());
        }
      },
      [&](int, int worker) {
        Eigen::VectorXd& acc = (*partial)[worker];
        *out += acc;
        acc.setZero();
      });
}
}  // namespace

bool KroneckerPreconditioner::Build(const TunableModel& model, const Dataset& data,
                                    const Eigen::VectorXd& weights, double lambda,
                                    const Eigen::VectorXd& diagonal) {
  FactoredRegressors f;
  if (!model.RegressorFactors(data.inputs, &f)) return false;
  const int inputs = static_cast<int>(f.sizes.size());
  std::vector<Eigen::MatrixXd> grams(inputs);
  for (int j = 0; j < inputs; ++j) grams[j].setZero(f.sizes[j], f.sizes[j]);
  double weight_sum = 0.0;
  for (int k = 0; k < data.num_samples(); ++k) {
    if (!f.factored[k]) continue;
    const double w = weights.size() ? weights[k] : 1.0;
    weight_sum += w;
    for (int j = 0; j < inputs; ++j) {
      const auto m = f.factors.row(k).segment(f.offsets[j], f.sizes[j]);
      grams[j].noalias() += w * m.transpose() * m;
    }
  }
  if (!(weight_sum > 0.0) || diagonal.size() == 0) return false;
  const double mu = std::max(lambda, kKroneckerShift * (diagonal.mean() - lambda));
  eigenvectors_.resize(inputs);
  // c prod_j lambda_j and c prod_j (G_j)_ii, Kronecker products in rule order (last input fastest).
  Eigen::VectorXd scaled = Eigen::VectorXd::Constant(1, weight_sum / data.num_samples());
  Eigen::VectorXd kronecker_diagonal = scaled;
  auto kron = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    Eigen::VectorXd out(a.size() * b.size());
    for (Eigen::Index i = 0; i < a.size(); ++i) out.segment(i * b.size(), b.size()) = a[i] * b;
    return out;
  };
  for (int j = 0; j < inputs; ++j) {
    const Eigen::MatrixXd g = grams[j] / weight_sum;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(g);
    eigenvectors_[j] = eigen.eigenvectors();
    scaled = kron(scaled, eigen.eigenvalues().cwiseMax(0.0));
    kronecker_diagonal = kron(kronecker_diagonal, g.diagonal());
  }
  if (kronecker_diagonal.size() != diagonal.size()) return false;
  inverse_eigenvalues_ = (scaled.array() + mu).inverse().matrix();
  inverse_scale_ = ((kronecker_diagonal.array() + mu) / diagonal.array()).sqrt().matrix();
  return inverse_eigenvalues_.allFinite() && inverse_scale_.allFinite();
}

void KroneckerPreconditioner::ModeProducts(bool transpose, Eigen::VectorXd* v) const {
  const Eigen::Index total = v->size();
  work_.resize(total);
  Eigen::Index before = 1;
  for (std::size_t j = 0; j < eigenvectors_.size(); ++j) {
    const Eigen::Index n = eigenvectors_[j].rows(), after = total / (before * n);
    for (Eigen::Index b = 0; b < before; ++b) {
      // The block of one index of the inputs before j: n rows (input j's sets) of `after` rules.
      using Block = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
      Block in(v->data() + b * n * after, n, after), out(work_.data() + b * n * after, n, after);
      if (transpose) {
        out.noalias() = eigenvectors_[j].transpose() * in;
      } else {
        out.noalias() = eigenvectors_[j] * in;
      }
    }
    v->swap(work_);
    before *= n;
  }
}

void KroneckerPreconditioner::Apply(const Eigen::VectorXd& r, Eigen::VectorXd* z) const {
  *z = r.cwiseProduct(inverse_scale_);
  ModeProducts(true, z);
  z->array() *= inverse_eigenvalues_.array();
  ModeProducts(false, z);
  z->array() *= inverse_scale_.array();
}

ConjugateGradientResult SolveByConjugateGradients(const SparseRegressors& phi, const Eigen::VectorXd& weights,
                                                  const Eigen::VectorXd& y, double lambda,
                                                  const Eigen::VectorXd& omega_ref, double tolerance,
                                                  int max_iterations,
                                                  const KroneckerPreconditioner* kronecker,
                                                  Eigen::VectorXd* omega, int threads) {
  const Eigen::VectorXd b = SparseRightHandSide(phi, weights, y) + lambda * omega_ref;
  // The Jacobi preconditioner: the diagonal of the normal matrix (only without kronecker).
  Eigen::VectorXd diagonal;
  if (kronecker == nullptr) diagonal = NormalDiagonal(phi, weights, lambda);
  ConjugateGradientResult result;
  const double b_norm = b.norm();
  if (b_norm == 0.0) {
    omega->setZero(phi.num_rules);
    result.converged = true;
    return result;
  }
  Eigen::VectorXd inverse_diagonal;
  if (kronecker == nullptr) {
    inverse_diagonal =
        (diagonal.array() > 0.0).select(diagonal.cwiseInverse(), Eigen::VectorXd::Ones(phi.num_rules));
  }
  Eigen::VectorXd q(phi.num_rules);
  std::vector<Eigen::VectorXd> partial;
  ApplyNormalMatrix(phi, weights, lambda, *omega, &q, threads, &partial);
  Eigen::VectorXd r = b - q;
  Eigen::VectorXd z;
  auto precondition = [&] {
    if (kronecker != nullptr) {
      kronecker->Apply(r, &z);
    } else {
      z = r.cwiseProduct(inverse_diagonal);
    }
  };
  precondition();
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  const double goal = tolerance * b_norm;
  double r_norm = r.norm();
  while (r_norm > goal && result.iterations < max_iterations) {
    ApplyNormalMatrix(phi, weights, lambda, p, &q, threads, &partial);
    const double pq = p.dot(q);
    if (!(pq > 0.0)) break;  // not positive definite (lambda = 0 and rules without data)
    const double step = rz / pq;
    *omega += step * p;
    r -= step * q;
    r_norm = r.norm();
    ++result.iterations;
    precondition();
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  result.relative_residual = r_norm / b_norm;
  result.converged = r_norm <= goal;
  return result;
}

}  // namespace nf::internal
