#include "nf/experiments/progress.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <sstream>

namespace nf {
namespace {
std::string Clock(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%d:%02d", s / 60, s % 60);
  return buffer;
}
}  // namespace

Progress::Progress(std::string label, int total, bool quiet, Style style, std::ostream* out)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      terminal_(style == Style::kBar || (style == Style::kAuto && isatty(STDERR_FILENO) != 0)),
      out_(out != nullptr ? out : &std::cerr),
      start_(std::chrono::steady_clock::now()) {}

void Progress::Done(const std::string& what) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double left = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
  std::ostringstream line;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? done_ * kWidth / total_ : kWidth;
    line << "\r" << label_ << " [" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] "
         << done_ << "/" << total_ << "  " << Clock(elapsed) << " elapsed, ~" << Clock(left) << " left  ";
  } else {
    line << label_ << ": " << done_ << "/" << total_ << " done (" << what << "), " << Clock(elapsed)
         << " elapsed, ~" << Clock(left) << " left\n";
  }
  *out_ << line.str() << std::flush;
}

void Progress::Finish() {
  if (quiet_ || !terminal_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  *out_ << "\n" << std::flush;
}

}  // namespace nf
