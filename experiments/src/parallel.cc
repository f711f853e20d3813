#include "nf/experiments/parallel.h"

#include <atomic>
#include <mutex>
#include <vector>

#include "nf/core/check.h"

namespace nf {

std::string ParallelForUntilInputError(const std::vector<int>& first, const std::vector<int>& rest, int jobs,
                                       const std::function<void(int)>& fn,
                                       const std::function<std::string(int)>& describe,
                                       const std::function<void()>& between) {
  std::mutex mutex;
  std::string error;
  std::atomic<bool> stop{false};
  auto run = [&](int i) {
    if (stop) return;
    try {
      fn(i);
    } catch (const InputError& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (error.empty()) error = describe(i) + ": " + e.what();
      stop = true;
    }
  };
  ParallelFor(static_cast<int>(first.size()), jobs, [&](int k) { run(first[k]); });
  if (!error.empty()) return error;
  if (between) between();
  ParallelFor(static_cast<int>(rest.size()), jobs, [&](int k) { run(rest[k]); });
  return error;
}

}  // namespace nf
