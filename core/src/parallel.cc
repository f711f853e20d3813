#include "nf/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace nf {

int ResolveJobs(int jobs) {
  if (jobs > 0) return jobs;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int WorkerCount(int n, int threads) { return std::max(1, std::min(ResolveJobs(threads), n)); }

namespace {
// Runs body(worker) on `workers` threads: the calling thread is worker 0.
void RunWorkers(int workers, const std::function<void(int)>& body) {
  std::vector<std::jthread> pool;
  pool.reserve(workers - 1);
  for (int t = 1; t < workers; ++t) pool.emplace_back([&body, t] { body(t); });
  body(0);
}  // the jthreads join here
}  // namespace

void ParallelFor(int n, int jobs, const std::function<void(int)>& fn) {
  const int threads = WorkerCount(n, jobs);
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  RunWorkers(threads, [&](int) {
    for (int i = next++; i < n; i = next++) fn(i);
  });
}

void ParallelForInOrder(int n, int threads, const std::function<void(int, int)>& work,
                        const std::function<void(int, int)>& commit) {
  const int workers = WorkerCount(n, threads);
  if (workers <= 1) {
    for (int i = 0; i < n; ++i) {
      work(i, 0);
      commit(i, 0);
    }
    return;
  }
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable turn;
  int committed = 0;  // items whose commit has returned (guarded by mutex)
  RunWorkers(workers, [&](int worker) {
    for (int i = next++; i < n; i = next++) {
      work(i, worker);
      std::unique_lock<std::mutex> lock(mutex);
      turn.wait(lock, [&] { return committed == i; });
      commit(i, worker);
      ++committed;
      turn.notify_all();
    }
  });
}

}  // namespace nf
