// Batches of runs on local threads that a config error stops. ParallelFor and ResolveJobs live in core
// (nf/core/parallel.h).
#ifndef NF_EXPERIMENTS_PARALLEL_H_
#define NF_EXPERIMENTS_PARALLEL_H_

#include <functional>
#include <string>
#include <vector>

#include "nf/core/parallel.h"

namespace nf {

// A config error stops a batch of runs at once. Runs fn(i) for every i in `first`, then, unless an error
// came, `between()` (if given) and fn(i) for every i in `rest`, each list in its order on `jobs` threads.
// The first nf::InputError a call throws stops it: calls not yet started are skipped, and the error's
// message prefixed by describe(i) is returned; "" if none came. fn must catch every other exception.
std::string ParallelForUntilInputError(const std::vector<int>& first, const std::vector<int>& rest, int jobs,
                                       const std::function<void(int)>& fn,
                                       const std::function<std::string(int)>& describe,
                                       const std::function<void()>& between = nullptr);
}  // namespace nf

#endif  // NF_EXPERIMENTS_PARALLEL_H_
