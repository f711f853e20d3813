#include "nf/control/analysis.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "nf/core/check.h"

namespace nf {
namespace {

struct Branch {
  size_t begin, end;  // [begin, end)
  bool rising;
};

// Splits the samples into maximal runs of monotone omega_ref (ties join the current run).
std::vector<Branch> Branches(const std::vector<double>& omega_ref) {
  std::vector<Branch> out;
  const size_t n = omega_ref.size();
  size_t begin = 0;
  int dir = 0;
  for (size_t i = 1; i < n; ++i) {
    const double d = omega_ref[i] - omega_ref[i - 1];
    const int s = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
    if (s == 0) continue;
    if (dir == 0) {
      dir = s;
    } else if (s != dir) {
      out.push_back({begin, i, dir > 0});
      begin = i;
      dir = s;
    }
  }
  if (dir != 0 && n > begin) out.push_back({begin, n, dir > 0});
  return out;
}

double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 2) return 0.0;
  double mx = 0.0, my = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

}  // namespace

SweepCharacteristic AnalyzeSweep(const std::vector<double>& omega, const std::vector<double>& omega_ref,
                                 const std::vector<double>& v, double still_speed, double sweep_min_rpm,
                                 double slope_margin_rpm) {
  NF_DEMAND(omega.size() == omega_ref.size() && omega.size() == v.size());
  SweepCharacteristic c;
  double sum_rl = 0, sum_ru = 0, sum_fl = 0, sum_fu = 0;
  for (const Branch& b : Branches(omega_ref)) {
    const auto [lo_it, hi_it] = std::minmax_element(omega.begin() + b.begin, omega.begin() + b.end);
    if (*lo_it > -sweep_min_rpm || *hi_it < sweep_min_rpm) continue;
    // The sample nearest to the zero crossing of the measured speed within the branch.
    size_t zero = b.begin;
    for (size_t i = b.begin; i < b.end; ++i) {
      if (std::abs(omega[i]) < std::abs(omega[zero])) zero = i;
    }
    if (std::abs(v[zero]) > still_speed) continue;  // no dead zone around 0 on this branch
    size_t first = zero, last = zero;
    while (first > b.begin && std::abs(v[first - 1]) <= still_speed) --first;
    while (last + 1 < b.end && std::abs(v[last + 1]) <= still_speed) ++last;
    const double a = omega[first], z = omega[last];
    if (b.rising) {
      sum_rl += a;
      sum_ru += z;
      ++c.rising_branches;
    } else {
      sum_fu += a;
      sum_fl += z;
      ++c.falling_branches;
    }
  }
  if (c.rising_branches == 0 || c.falling_branches == 0) {
    c.message = "AnalyzeSweep(): need at least one complete rising and one complete falling branch across ±" +
                std::to_string(sweep_min_rpm) + " rpm with the piston still around 0 rpm";
    return c;
  }
  c.rising_lower_rpm = sum_rl / c.rising_branches;
  c.rising_upper_rpm = sum_ru / c.rising_branches;
  c.falling_lower_rpm = sum_fl / c.falling_branches;
  c.falling_upper_rpm = sum_fu / c.falling_branches;
  c.hysteresis_upper_rpm = c.rising_upper_rpm - c.falling_upper_rpm;
  c.hysteresis_lower_rpm = c.rising_lower_rpm - c.falling_lower_rpm;

  const double upper = std::max(c.rising_upper_rpm, c.falling_upper_rpm) + slope_margin_rpm;
  const double lower = std::min(c.rising_lower_rpm, c.falling_lower_rpm) - slope_margin_rpm;
  std::vector<double> px, py, nx, ny;
  const double w_max = *std::max_element(omega.begin(), omega.end());
  const double w_min = *std::min_element(omega.begin(), omega.end());
  double s_max = 0, s_min = 0;
  int n_max = 0, n_min = 0;
  // Branch speed gap on a 50 rpm grid: mean v per (bin, branch).
  std::map<long, std::pair<double, int>> rising_bins, falling_bins;
  const std::vector<Branch> branches = Branches(omega_ref);
  for (const Branch& b : branches) {
    for (size_t i = b.begin; i < b.end; ++i) {
      if (omega[i] > upper) {
        px.push_back(omega[i]);
        py.push_back(v[i]);
      } else if (omega[i] < lower) {
        nx.push_back(omega[i]);
        ny.push_back(v[i]);
      }
      if (omega[i] >= w_max - 0.02 * std::abs(w_max)) {
        s_max += v[i];
        ++n_max;
      }
      if (omega[i] <= w_min + 0.02 * std::abs(w_min)) {
        s_min += v[i];
        ++n_min;
      }
      if (omega[i] > upper || omega[i] < lower) {
        auto& bin = (b.rising ? rising_bins : falling_bins)[std::lround(omega[i] / 50.0)];
        bin.first += v[i];
        ++bin.second;
      }
    }
  }
  c.positive_slope = Slope(px, py);
  c.negative_slope = Slope(nx, ny);
  c.speed_at_max_omega = n_max > 0 ? s_max / n_max : 0.0;
  c.speed_at_min_omega = n_min > 0 ? s_min / n_min : 0.0;
  for (const auto& [bin, r] : rising_bins) {
    const auto it = falling_bins.find(bin);
    if (it == falling_bins.end()) continue;
    c.max_branch_speed_gap =
        std::max(c.max_branch_speed_gap, std::abs(r.first / r.second - it->second.first / it->second.second));
  }
  c.valid = true;
  return c;
}

std::vector<StillInterval> FindStillIntervals(const Trace& trace, double turning_rpm, double still_speed,
                                              double min_duration, double t_start) {
  std::vector<StillInterval> out;
  const int n = trace.size();
  int i = 0;
  while (i < n) {
    const bool still = trace.t[i] >= t_start && std::abs(trace.omega[i]) >= turning_rpm &&
                       std::abs(trace.v[i]) <= still_speed;
    if (!still) {
      ++i;
      continue;
    }
    StillInterval s;
    s.t_begin = trace.t[i];
    s.omega_min = s.omega_max = trace.omega[i];
    int j = i;
    while (j + 1 < n && std::abs(trace.omega[j + 1]) >= turning_rpm &&
           std::abs(trace.v[j + 1]) <= still_speed) {
      ++j;
      s.omega_min = std::min(s.omega_min, trace.omega[j]);
      s.omega_max = std::max(s.omega_max, trace.omega[j]);
    }
    s.t_end = trace.t[j];
    if (s.t_end - s.t_begin >= min_duration) out.push_back(s);
    i = j + 1;
  }
  return out;
}

TrackingErrors AnalyzeTracking(const Trace& trace, double stroke, double t_start) {
  NF_DEMAND(stroke > 0.0);
  TrackingErrors e;
  const int n = trace.size();
  std::vector<double> slope(n, 0.0);
  double max_slope = 0.0;
  for (int i = 1; i + 1 < n; ++i) {
    slope[i] = (trace.y_ref[i + 1] - trace.y_ref[i - 1]) / (trace.t[i + 1] - trace.t[i - 1]);
    max_slope = std::max(max_slope, std::abs(slope[i]));
  }
  double sum = 0, sum_r = 0, sum_f = 0;
  int cnt = 0, cnt_r = 0, cnt_f = 0;
  for (int i = 0; i < n; ++i) {
    if (trace.t[i] < t_start) continue;
    const double err = 100.0 * (trace.y_ref[i] - trace.y[i]) / stroke;
    sum += err * err;
    ++cnt;
    e.max_abs_percent = std::max(e.max_abs_percent, std::abs(err));
    e.max_positive_percent = std::max(e.max_positive_percent, err);
    e.max_negative_percent = std::max(e.max_negative_percent, -err);
    if (slope[i] > 0.01 * max_slope) {
      sum_r += err * err;
      ++cnt_r;
    } else if (slope[i] < -0.01 * max_slope) {
      sum_f += err * err;
      ++cnt_f;
    }
  }
  e.rms_percent = cnt > 0 ? std::sqrt(sum / cnt) : 0.0;
  e.rising_rms_percent = cnt_r > 0 ? std::sqrt(sum_r / cnt_r) : 0.0;
  e.falling_rms_percent = cnt_f > 0 ? std::sqrt(sum_f / cnt_f) : 0.0;
  return e;
}

double AmplitudeRatio(const std::vector<double>& t, const std::vector<double>& u,
                      const std::vector<double>& y, double frequency, double t_start) {
  NF_DEMAND(t.size() == u.size() && t.size() == y.size());
  std::vector<size_t> idx;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t_start) idx.push_back(i);
  }
  NF_DEMAND(idx.size() >= 3);
  Eigen::MatrixXd a(idx.size(), 3);
  Eigen::VectorXd bu(idx.size()), by(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const double th = 2.0 * std::numbers::pi * frequency * t[idx[k]];
    a(k, 0) = std::sin(th);
    a(k, 1) = std::cos(th);
    a(k, 2) = 1.0;
    bu[k] = u[idx[k]];
    by[k] = y[idx[k]];
  }
  const auto qr = a.colPivHouseholderQr();
  const Eigen::Vector3d cu = qr.solve(bu), cy = qr.solve(by);
  const double au = std::hypot(cu[0], cu[1]);
  return au > 0.0 ? std::hypot(cy[0], cy[1]) / au : 0.0;
}

double BandwidthFromResponse(const std::vector<double>& frequencies, const std::vector<double>& ratios) {
  NF_DEMAND(frequencies.size() == ratios.size() && frequencies.size() >= 2 && ratios[0] > 0.0);
  const double level = std::sqrt(0.5);
  for (size_t i = 1; i < frequencies.size(); ++i) {
    NF_DEMAND(frequencies[i] > frequencies[i - 1] && frequencies[i - 1] > 0.0);
    const double r1 = ratios[i] / ratios[0];
    if (r1 >= level) continue;
    const double r0 = ratios[i - 1] / ratios[0];
    const double w = r0 > r1 ? (r0 - level) / (r0 - r1) : 1.0;
    return std::exp(std::log(frequencies[i - 1]) +
                    w * (std::log(frequencies[i]) - std::log(frequencies[i - 1])));
  }
  return 0.0;
}

MidLevelLags MeasureMidLevelLags(const Trace& trace, double level, double t_start) {
  const int n = trace.size();
  // Interpolated crossing times of `x` through `level` in direction `s` (+1 up, -1 down).
  auto crossings = [&](const std::vector<double>& x, double s) {
    std::vector<double> out;
    for (int i = 1; i < n; ++i) {
      const double a = s * (x[i - 1] - level), b = s * (x[i] - level);
      if (a < 0.0 && b >= 0.0) out.push_back(trace.t[i - 1] + (trace.t[i] - trace.t[i - 1]) * (-a / (b - a)));
    }
    return out;
  };
  MidLevelLags out;
  for (const double s : {1.0, -1.0}) {
    const std::vector<double> ref = crossings(trace.y_ref, s), pos = crossings(trace.y, s);
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      if (ref[k] < t_start) continue;
      const auto it = std::lower_bound(pos.begin(), pos.end(), ref[k]);
      if (it == pos.end() || (k + 1 < ref.size() && *it >= ref[k + 1])) continue;
      sum += *it - ref[k];
      ++count;
    }
    const double mean = count > 0 ? sum / count : std::numeric_limits<double>::quiet_NaN();
    (s > 0 ? out.rising_s : out.falling_s) = mean;
    (s > 0 ? out.rising_crossings : out.falling_crossings) = count;
  }
  return out;
}

DeadZonePressure MeasureDeadZonePressure(const Trace& trace, double lower_rpm, double upper_rpm,
                                         double turning_rpm, double still_speed, double t_start) {
  DeadZonePressure out;
  double inside = 0.0, moving = 0.0;
  for (int i = 0; i < trace.size(); ++i) {
    if (trace.t[i] < t_start) continue;
    const double w = trace.omega[i];
    if (std::abs(w) >= turning_rpm && w >= lower_rpm && w <= upper_rpm) {
      inside += std::abs(trace.p_load[i]);
      ++out.inside_samples;
    }
    if (std::abs(trace.v[i]) > still_speed) {
      moving += std::abs(trace.p_load[i]);
      ++out.moving_samples;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.inside_mean_abs_bar = out.inside_samples > 0 ? inside / out.inside_samples : nan;
  out.moving_mean_abs_bar = out.moving_samples > 0 ? moving / out.moving_samples : nan;
  return out;
}

}  // namespace nf
