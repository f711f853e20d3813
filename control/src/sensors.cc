#include "nf/control/sensors.h"

#include <cmath>
#include <numbers>

#include "nf/core/check.h"

namespace nf {

Sensors::Sensors(const SensorConfig& config, double sample_period, std::uint64_t seed)
    : config_(config), period_(sample_period), seed_(seed) {
  std::string error;
  NF_THROW_UNLESS(config_.IsValid(&error), "Sensors: invalid sensor config: " << error);
  NF_THROW_UNLESS(period_ > 0.0, "Sensors: sample period = " << period_ << " s, expected > 0");
  derivative_ = config_.velocity_mode == "derivative";
  filter_decay_ = std::exp(-2.0 * std::numbers::pi * config_.velocity_filter_cutoff_hz * period_);
  // Multiplications by reciprocals instead of divisions: the quantisation is on the loop's critical path
  // (measure -> control -> plant), where a division's latency is three multiplications'.
  inverse_resolution_ = config_.position_resolution > 0.0 ? 1.0 / config_.position_resolution : 0.0;
  filter_gain_ = (1.0 - filter_decay_) / period_;
  Reset();
}

void Sensors::Reset() {
  normal_.Seed(seed_);
  first_ = true;
  last_y_ = 0.0;
  v_filtered_ = 0.0;
}

}  // namespace nf
