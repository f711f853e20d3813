// Measurements on simulated (or recorded) runs: the static characteristic of a pump-speed sweep (Fig. 8),
// the intervals where the pump turns but the piston stands still (Fig. 11), tracking errors per
// direction (Fig. 10) and the amplitude ratio of a sinusoidal response (closed-loop bandwidth).
// Everything here is computed from the outputs alone: nothing is taken from the plant's parameters.
#ifndef NF_CONTROL_ANALYSIS_H_
#define NF_CONTROL_ANALYSIS_H_

#include <string>
#include <vector>

#include "nf/control/trace.h"

namespace nf {

// The piston-speed vs pump-speed characteristic measured on an up-and-down sweep.
// On each branch (rising or falling speed reference) the dead zone is the speed interval of the run of
// samples with |v| <= still_speed around ω = 0; only branches that cross from below -sweep_min_rpm to
// above +sweep_min_rpm (or back) are used, and the edges are averaged over them.
struct SweepCharacteristic {
  bool valid = false;  // false if no complete branch of either kind was found (see message)
  std::string message;
  int rising_branches = 0, falling_branches = 0;
  double rising_lower_rpm = 0.0;   // rising branch: speed where the retracting piston stops [rpm]
  double rising_upper_rpm = 0.0;   // rising branch: speed where the piston starts extending [rpm]
  double falling_upper_rpm = 0.0;  // falling branch: speed where the extending piston stops [rpm]
  double falling_lower_rpm = 0.0;  // falling branch: speed where the piston starts retracting [rpm]
  // Hysteresis of the edges [rpm], >= 0 when the breakaway needs more speed than the stop:
  // rising_upper - falling_upper and rising_lower - falling_lower.
  double hysteresis_upper_rpm = 0.0;
  double hysteresis_lower_rpm = 0.0;
  // Least-squares slopes dv/dω outside the dead zone (|ω| beyond the edges + slope_margin_rpm)
  // [(m/s)/rpm], both > 0 for a sane plant.
  double positive_slope = 0.0;
  double negative_slope = 0.0;
  // Mean piston speed at the extreme pump speeds (|ω| within 2 % of the extreme) [m/s].
  double speed_at_max_omega = 0.0;
  double speed_at_min_omega = 0.0;
  // Largest |v_rising - v_falling| at the same pump speed outside the dead zone [m/s] (the hysteresis
  // of the moving part of the curve), on a 50 rpm grid.
  double max_branch_speed_gap = 0.0;
};

// omega: measured pump speed [rpm]; omega_ref: the sweep command [rpm] (gives the branch); v [m/s].
SweepCharacteristic AnalyzeSweep(const std::vector<double>& omega, const std::vector<double>& omega_ref,
                                 const std::vector<double>& v, double still_speed = 1e-4,
                                 double sweep_min_rpm = 2000.0, double slope_margin_rpm = 300.0);

// A time interval where the pump turns (|ω| >= turning_rpm) while the piston stands still (|v| <=
// still_speed), lasting at least min_duration.
struct StillInterval {
  double t_begin = 0.0, t_end = 0.0;        // [s]
  double omega_min = 0.0, omega_max = 0.0;  // pump speed range during the interval [rpm]
};
std::vector<StillInterval> FindStillIntervals(const Trace& trace, double turning_rpm = 50.0,
                                              double still_speed = 1e-4, double min_duration = 0.01,
                                              double t_start = 0.0);

// Tracking error e = y_ref - y in % of the stroke, from t_start on; "rising"/"falling" split by the sign
// of dy_ref/dt (samples with |dy_ref/dt| below 1 % of its maximum are left out of both).
struct TrackingErrors {
  double rms_percent = 0.0;
  double max_abs_percent = 0.0;
  double max_positive_percent = 0.0;  // largest e > 0 (piston behind while extending)
  double max_negative_percent = 0.0;  // largest -e (piston behind while retracting), as a positive number
  double rising_rms_percent = 0.0;
  double falling_rms_percent = 0.0;
};
TrackingErrors AnalyzeTracking(const Trace& trace, double stroke, double t_start = 0.0);

// Amplitude ratio |Y|/|U| at `frequency` [Hz] of two signals sampled at `t`, from least-squares fits of
// a·sin + b·cos + c over t >= t_start.
double AmplitudeRatio(const std::vector<double>& t, const std::vector<double>& u,
                      const std::vector<double>& y, double frequency, double t_start);

// The -3 dB bandwidth [Hz] of a measured amplitude response: the lowest frequency where
// ratios[i] / ratios[0] falls below 1/√2, interpolated linearly in log-frequency between the two grid
// points around the crossing. Normalising by the lowest-frequency ratio removes the static loss of
// the dead zone (which lowers the gain at every frequency). `frequencies` ascending, > 0, same size as
// `ratios` (>= 2); ratios[0] > 0. Returns 0 if the response never falls below -3 dB on the grid.
double BandwidthFromResponse(const std::vector<double>& frequencies, const std::vector<double>& ratios);

// The time delay of the piston behind its reference at the middle level (Fig. 10a), per direction. A
// rising crossing is a time t_r where y_ref passes `level` upwards (t >= t_start); its lag is t_y - t_r,
// where t_y is the first later time where y passes `level` upwards (crossing times interpolated linearly
// between samples). Falling crossings the same downwards. A crossing whose piston crossing does not come
// before the next reference crossing of the same direction is left out. NaN where there is none.
struct MidLevelLags {
  double rising_s = 0.0;   // mean lag of the rising crossings [s] (the piston extends: ω > 0)
  double falling_s = 0.0;  // mean lag of the falling crossings [s] (the piston retracts: ω < 0)
  int rising_crossings = 0, falling_crossings = 0;
};
MidLevelLags MeasureMidLevelLags(const Trace& trace, double level, double t_start = 0.0);

// The load pressure on the piston (p_load, bar) while the pump turns inside the dead zone against while
// the piston moves (section 5.1: "there is no pressure difference on the piston to move it"), from
// t_start on. Inside: turning_rpm <= |ω| and lower_rpm <= ω <= upper_rpm. Moving: |v| > still_speed.
// Means of |p_load| over each set of samples [bar]; NaN for an empty set.
struct DeadZonePressure {
  double inside_mean_abs_bar = 0.0;
  double moving_mean_abs_bar = 0.0;
  int inside_samples = 0, moving_samples = 0;
};
DeadZonePressure MeasureDeadZonePressure(const Trace& trace, double lower_rpm, double upper_rpm,
                                         double turning_rpm, double still_speed, double t_start = 0.0);

}  // namespace nf

#endif  // NF_CONTROL_ANALYSIS_H_
