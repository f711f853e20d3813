// Small pieces every benchmark program's summary uses.
#ifndef NF_TESTS_BENCHMARKS_BENCHMARK_UTIL_H_
#define NF_TESTS_BENCHMARKS_BENCHMARK_UTIL_H_

#include <benchmark/benchmark.h>
#include <time.h>

namespace nf::bench {

// Nanoseconds in one `unit` of Google Benchmark's reported times.
inline double NanosPer(benchmark::TimeUnit unit) {
  switch (unit) {
    case benchmark::kNanosecond:
      return 1.0;
    case benchmark::kMicrosecond:
      return 1e3;
    case benchmark::kMillisecond:
      return 1e6;
    case benchmark::kSecond:
      return 1e9;
  }
  return 1.0;
}

// The word a summary line prints after a target.
inline const char* Verdict(bool met) { return met ? "met" : "MISSED"; }

// CPU seconds used by the calling thread (load on the other core does not count).
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace nf::bench

#endif  // NF_TESTS_BENCHMARKS_BENCHMARK_UTIL_H_
