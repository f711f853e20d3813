// The sensor set the controller sees (the chapter's A/D converters): piston position with quantisation
// and Gaussian noise, piston speed by filtered differentiation of the measured position or as a noisy
// measurement, and motor speed with Gaussian noise. Sampled at the controller period; seeded (the noise
// comes from NormalGenerator: the same sequence for a seed on every platform).
//
// @system
// name: Sensors
// input_ports:
// - y [m], v [m/s], omega [rpm]  (true plant outputs)
// output_ports:
// - y [m], v [m/s], omega [rpm]  (measured)
// @endsystem
#ifndef NF_CONTROL_SENSORS_H_
#define NF_CONTROL_SENSORS_H_

#include <cmath>
#include <cstdint>
#include <string>

#include "nf/control/normal_generator.h"
#include "nf/control/plant.h"
#include "nf/core/option_archive.h"

namespace nf {

struct SensorConfig {
  // Position quantisation step [m], >= 0 (0: none). 5 µm: a 16-bit reading of the 0.2 m stroke (3 µm),
  // rounded up.
  double position_resolution = 5e-6;
  // Standard deviation of the Gaussian position noise [m], >= 0.
  double position_noise_std = 1e-5;
  // How the piston speed is obtained: "derivative" (first-order filtered difference of the measured
  // position) or "measured" (true speed plus Gaussian noise, e.g. a velocity transducer).
  std::string velocity_mode = "derivative";
  // Cut-off frequency of the differentiation filter [Hz], > 0 ("derivative" mode).
  double velocity_filter_cutoff_hz = 30.0;
  // Standard deviation of the speed noise [m/s], >= 0 ("measured" mode).
  double velocity_noise_std = 1e-3;
  // Standard deviation of the motor-speed noise [rpm], >= 0 (the drive's encoder/resolver output).
  double omega_noise_std = 1.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(Field("position_resolution", &position_resolution)
                 .Unit("m")
                 .AtLeast(0)
                 .Doc("position quantisation step; 0: none"));
    a->Visit(Field("position_noise_std", &position_noise_std).Unit("m").AtLeast(0).Doc("position noise sd"));
    a->Visit(Field("velocity_mode", &velocity_mode)
                 .Unit("-")
                 .Doc("derivative (filtered difference of the position) or measured"));
    a->Check(velocity_mode == "derivative" || velocity_mode == "measured",
             "velocity_mode",
             "'derivative' or 'measured'");
    a->Visit(Field("velocity_filter_cutoff_hz", &velocity_filter_cutoff_hz)
                 .Unit("Hz")
                 .Greater(0)
                 .Doc("cutoff of the velocity filter"));
    a->Visit(
        Field("velocity_noise_std", &velocity_noise_std).Unit("m/s").AtLeast(0).Doc("velocity noise sd"));
    a->Visit(Field("omega_noise_std", &omega_noise_std).Unit("rpm").AtLeast(0).Doc("motor-speed noise sd"));
  }
  bool IsValid(std::string* error) const { return ValidateOptions(*this, error); }
};

struct SensorReading {
  double y = 0.0;      // [m]
  double v = 0.0;      // [m/s]
  double omega = 0.0;  // [rpm]
};

class Sensors {
 public:
  // `sample_period` [s] > 0 is the period between Measure() calls. Throws InputError for a bad config.
  Sensors(const SensorConfig& config, double sample_period, std::uint64_t seed);
  // Back to the state after construction (same noise sequence).
  void Reset();
  // One sample of the true outputs (inline: it is on the closed loop's critical path).
  SensorReading Measure(const PlantOutputs& truth);

  const SensorConfig& config() const { return config_; }

 private:
  SensorConfig config_;
  double period_;
  std::uint64_t seed_;
  bool derivative_;
  double filter_decay_;
  double inverse_resolution_;  // 1 / position_resolution (0 when there is no quantisation)
  double filter_gain_;         // (1 - filter_decay_) / period_
  NormalGenerator normal_;  // ziggurat + xoshiro256++ (normal_generator.h): deterministic per seed
  bool first_ = true;
  double last_y_ = 0.0, v_filtered_ = 0.0;
};

inline SensorReading Sensors::Measure(const PlantOutputs& truth) {
  SensorReading out;
  double y = truth.y;
  if (config_.position_noise_std > 0.0) y += config_.position_noise_std * normal_();
  // nearbyint (one instruction) rather than round (a libm call): they differ only at exact ties.
  if (config_.position_resolution > 0.0)
    y = std::nearbyint(y * inverse_resolution_) * config_.position_resolution;
  out.y = y;
  if (derivative_) {
    if (!first_) {
      // v <- a v + (1 - a) (y - y_prev) / T
      v_filtered_ = filter_decay_ * v_filtered_ + filter_gain_ * (y - last_y_);
    }
    out.v = v_filtered_;
  } else {
    out.v = truth.v + (config_.velocity_noise_std > 0.0 ? config_.velocity_noise_std * normal_() : 0.0);
  }
  last_y_ = y;
  first_ = false;
  out.omega = truth.omega + (config_.omega_noise_std > 0.0 ? config_.omega_noise_std * normal_() : 0.0);
  return out;
}

}  // namespace nf

#endif  // NF_CONTROL_SENSORS_H_
