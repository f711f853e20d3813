#include "nf/experiments/parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace nf {

int ResolveJobs(int jobs) {
  if (jobs > 0) return jobs;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void ParallelFor(int n, int jobs, const std::function<void(int)>& fn) {
  const int threads = std::min(ResolveJobs(jobs), std::max(n, 1));
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) fn(i);
    });
  }
  for (auto& thread : pool) thread.join();
}

}  // namespace nf
