#include "nf/core/memory_budget.h"

#include <malloc.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "nf/core/check.h"

namespace nf {

namespace {
std::atomic<double>& Limit() {
  static std::atomic<double> limit{std::numeric_limits<double>::infinity()};
  return limit;
}

// The number after `key` on the first line of the /proc file `path` that starts with it and has one
// ("MemAvailable:" of /proc/meminfo, "VmHWM:" of /proc/self/status: kB), NaN if none.
double ProcFieldKb(const char* path, const char* key) {
  std::ifstream file(path);
  for (std::string line; std::getline(file, line);) {
    if (line.rfind(key, 0) != 0) continue;
    std::istringstream fields(line.substr(std::strlen(key)));
    double kib = 0.0;
    if (fields >> kib) return kib;
  }
  return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

double AvailableMemoryBytes() {
  const double kib = ProcFieldKb("/proc/meminfo", "MemAvailable:");
  return std::isnan(kib) ? std::numeric_limits<double>::infinity() : kib * 1024.0;
}

void SetMemoryLimitBytes(double bytes) {
  NF_THROW_UNLESS(bytes > 0.0, "memory limit " << bytes << ": expected a size > 0 bytes");
  Limit().store(bytes);
}

double MemoryLimitBytes() { return Limit().load(); }

ScopedMemoryLimit::ScopedMemoryLimit(double bytes) : previous_(MemoryLimitBytes()) {
  SetMemoryLimitBytes(bytes);
}

ScopedMemoryLimit::~ScopedMemoryLimit() { Limit().store(previous_); }

double ParseMemorySize(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::string unit = used > 0 ? text.substr(used) : "";
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b') && unit != "b") unit.pop_back();
  double scale = 0.0;
  if (unit.empty() || unit == "B") scale = 1.0;
  if (unit == "k" || unit == "K") scale = 1e3;
  if (unit == "M" || unit == "m") scale = 1e6;
  if (unit == "G" || unit == "g") scale = 1e9;
  if (unit == "T" || unit == "t") scale = 1e12;
  NF_THROW_UNLESS(used > 0 && scale > 0.0 && std::isfinite(value * scale) && value > 0.0,
                  option << " '" << text << "': expected a size > 0 such as 4G, 512M, 100k or 1e9 (bytes)");
  return value * scale;
}

std::string FormatBytes(double bytes) {
  char buffer[64];
  if (bytes >= 1e9) {
    std::snprintf(buffer, sizeof(buffer), "%.3g GB", bytes / 1e9);
  } else if (bytes >= 1e6) {
    std::snprintf(buffer, sizeof(buffer), "%.3g MB", bytes / 1e6);
  } else if (bytes >= 1e3) {
    std::snprintf(buffer, sizeof(buffer), "%.3g kB", bytes / 1e3);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.3g B", bytes);
  }
  return buffer;
}

void RequireMemory(double bytes, const std::string& what, const std::string& advice) {
  const double limit = MemoryLimitBytes();
  if (bytes > limit) {
    throw InputError(what + " would take " + FormatBytes(bytes) + ", more than the --max-memory limit of " +
                     FormatBytes(limit) + "; " + advice);
  }
  const double available = AvailableMemoryBytes();
  if (!(bytes <= available)) {
    throw InputError(what + " would take " + FormatBytes(bytes) + ", more than the " +
                     FormatBytes(available) + " available; " + advice);
  }
}

void PeakResidentBytes::Start() {
  malloc_trim(0);
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.close();
  reset_ = static_cast<bool>(clear);
  before_ = ProcFieldKb("/proc/self/status", "VmRSS:");
}

double PeakResidentBytes::Bytes() const {
  if (!reset_) return std::numeric_limits<double>::quiet_NaN();
  return 1024.0 * (ProcFieldKb("/proc/self/status", "VmHWM:") - before_);
}

}  // namespace nf
