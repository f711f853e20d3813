// Progress of a long command (reproduce, compare): on a terminal a bar with the time left, redrawn in
// place on stderr; otherwise one plain line per finished item. Thread-safe.
#ifndef NF_EXPERIMENTS_PROGRESS_H_
#define NF_EXPERIMENTS_PROGRESS_H_

#include <chrono>
#include <mutex>
#include <string>

namespace nf {

class Progress {
 public:
  // `total` items; nothing is printed if `quiet`.
  Progress(std::string label, int total, bool quiet);
  // One item finished (`what` names it, e.g. "fig21 / gd / seed 3").
  void Done(const std::string& what);
  // Ends the bar's line (no-op for plain output).
  void Finish();

 private:
  std::string label_;
  int total_;
  int done_ = 0;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace nf

#endif  // NF_EXPERIMENTS_PROGRESS_H_
