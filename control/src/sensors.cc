#include "nf/control/sensors.h"

#include <cmath>
#include <numbers>

#include "nf/core/check.h"
#include "nf/core/options.h"

namespace nf {

bool SensorConfig::IsValid(std::string* error) const {
  NF_OPTION_GE(position_resolution, 0.0);
  NF_OPTION_GE(position_noise_std, 0.0);
  NF_OPTION_CHECK(velocity_mode == "derivative" || velocity_mode == "measured",
                  "velocity_mode = '" + velocity_mode + "', expected 'derivative' or 'measured'");
  NF_OPTION_GT(velocity_filter_cutoff_hz, 0.0);
  NF_OPTION_GE(velocity_noise_std, 0.0);
  NF_OPTION_GE(omega_noise_std, 0.0);
  return true;
}

Sensors::Sensors(const SensorConfig& config, double sample_period, std::uint64_t seed)
    : config_(config), period_(sample_period), seed_(seed) {
  std::string error;
  NF_THROW_UNLESS(config_.IsValid(&error), "Sensors: invalid sensor config: " << error);
  NF_THROW_UNLESS(period_ > 0.0, "Sensors: sample period = " << period_ << " s, expected > 0");
  derivative_ = config_.velocity_mode == "derivative";
  filter_decay_ = std::exp(-2.0 * std::numbers::pi * config_.velocity_filter_cutoff_hz * period_);
  Reset();
}

void Sensors::Reset() {
  normal_.Seed(seed_);
  first_ = true;
  last_y_ = 0.0;
  v_filtered_ = 0.0;
}

SensorReading Sensors::Measure(const PlantOutputs& truth) {
  SensorReading out;
  double y = truth.y;
  if (config_.position_noise_std > 0.0) y += config_.position_noise_std * normal_();
  // nearbyint (one instruction) rather than round (a libm call): they differ only at exact ties.
  if (config_.position_resolution > 0.0)
    y = std::nearbyint(y / config_.position_resolution) * config_.position_resolution;
  out.y = y;
  if (derivative_) {
    if (!first_) {
      const double raw = (y - last_y_) / period_;
      v_filtered_ = filter_decay_ * v_filtered_ + (1.0 - filter_decay_) * raw;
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
