// Runs fn(0) ... fn(n-1) on `jobs` local threads (jobs <= 0: the number of cores). fn must not throw
// (catch inside and record); items are taken in index order, so results written by index do not depend
// on `jobs`.
#ifndef NF_EXPERIMENTS_PARALLEL_H_
#define NF_EXPERIMENTS_PARALLEL_H_

#include <functional>

namespace nf {

void ParallelFor(int n, int jobs, const std::function<void(int)>& fn);
// jobs <= 0 -> std::thread::hardware_concurrency() (at least 1).
int ResolveJobs(int jobs);

}  // namespace nf

#endif  // NF_EXPERIMENTS_PARALLEL_H_
