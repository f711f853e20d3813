// The grid of firing strengths, eq. (27), shared by FuzzySystem's dense paths (NormalizedBasis,
// FiringStrengths, EvaluateWithGradient).
#ifndef NF_CORE_SRC_SEPARABLE_BASIS_H_
#define NF_CORE_SRC_SEPARABLE_BASIS_H_

#include "nf/core/t_norm.h"

namespace nf::internal {

// d_l = T_j mu_j[i_j(l)] for every rule l of the grid (last input fastest), in place into d (size
// prod_j sizes[j]), from the memberships of input j at mu + offsets[j].
void ExpandGrid(TNorm t_norm, const double* mu, const int* offsets, const int* sizes, int m, double* d);

}  // namespace nf::internal

#endif  // NF_CORE_SRC_SEPARABLE_BASIS_H_
