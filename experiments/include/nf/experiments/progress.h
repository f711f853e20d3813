// Progress of a long command (reproduce, compare): on a terminal a bar with the time left, redrawn in
// place on stderr; otherwise one plain line per finished item. Thread-safe.
//
//   terminal:  "\rcompare [##########....................] 4/12  0:09 elapsed, ~0:18 left  "
//   otherwise: "compare: 4/12 done (fig21 / gd / seed 4), 0:09 elapsed, ~0:18 left\n"
//
// The time left is the mean time per finished item times the items left.
#ifndef NF_EXPERIMENTS_PROGRESS_H_
#define NF_EXPERIMENTS_PROGRESS_H_

#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

namespace nf {

class Progress {
 public:
  enum class Style {
    kAuto,   // kBar if stderr is a terminal, else kLines
    kBar,    // one line redrawn in place
    kLines,  // one line per finished item
  };
  // `total` items; nothing is printed if `quiet`. `out` defaults to std::cerr.
  Progress(std::string label, int total, bool quiet, Style style = Style::kAuto, std::ostream* out = nullptr);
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
  std::ostream* out_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace nf

#endif  // NF_EXPERIMENTS_PROGRESS_H_
