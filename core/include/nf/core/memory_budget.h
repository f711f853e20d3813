// Memory before allocation: an algorithm that is about to allocate a large block (normal equations,
// a Jacobian, a covariance) states its size first, so that a fit too large for the machine stops with a
// message instead of a std::bad_alloc, or a machine that swaps for minutes.
//
// The budget is the smaller of the memory the system has available and a process-wide limit (the
// `--max-memory` option of `nfdrive fit` and `nfdrive run`; unlimited by default).
#ifndef NF_CORE_MEMORY_BUDGET_H_
#define NF_CORE_MEMORY_BUDGET_H_

#include <string>

namespace nf {

// The memory this process may still allocate [bytes]: MemAvailable of /proc/meminfo, or, where that
// cannot be read, an unlimited budget.
double AvailableMemoryBytes();

// The process-wide limit [bytes] that RequireMemory applies besides AvailableMemoryBytes(); infinity
// (the default) for none. Throws InputError unless `bytes` > 0 (NaN included).
void SetMemoryLimitBytes(double bytes);
double MemoryLimitBytes();

// Sets the limit for its lifetime and restores the previous one (tests, one command).
class ScopedMemoryLimit {
 public:
  explicit ScopedMemoryLimit(double bytes);
  ~ScopedMemoryLimit();
  ScopedMemoryLimit(const ScopedMemoryLimit&) = delete;
  ScopedMemoryLimit& operator=(const ScopedMemoryLimit&) = delete;

 private:
  double previous_;
};

// "4G", "512M", "100k", "2.5GB", "1e9" (bytes) -> bytes; decimal units (k = 1e3, M = 1e6, G = 1e9,
// T = 1e12), an optional trailing B. Throws InputError naming `option` unless the value is a finite
// number > 0 with one of those units.
double ParseMemorySize(const std::string& text, const std::string& option);

// "1.23 GB" (or MB, kB, B): a size for messages.
std::string FormatBytes(double bytes);

// Throws InputError unless `bytes` fit in the budget: "`what` would take 12.3 GB, more than the
// 8.1 GB available; `advice`" (or "more than the --max-memory limit of 1 GB").
void RequireMemory(double bytes, const std::string& what, const std::string& advice);

// Peak resident memory of a piece of work [bytes], to set beside an estimate (benchmarks, tests):
// Start() returns freed heap memory to the system (malloc_trim) and resets the kernel's high-water mark
// of the resident set (writing 5 to /proc/self/clear_refs); Bytes() is VmHWM of /proc/self/status less
// VmRSS at Start(). So it counts the pages the work touched beyond what was resident before, at their
// peak; NaN where /proc does not allow the reset.
class PeakResidentBytes {
 public:
  void Start();
  double Bytes() const;

 private:
  bool reset_ = false;
  double before_ = 0.0;
};

}  // namespace nf

#endif  // NF_CORE_MEMORY_BUDGET_H_
