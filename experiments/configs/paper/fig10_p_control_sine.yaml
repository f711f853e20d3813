# Fig. 10: the rig under the coarse proportional position controller with a sinusoidal reference:
# asymmetric time delay and high tracking errors; pump turning while the piston stands still.
# Also the closed-loop frequency response (bandwidth:), section 5.1: above 1 Hz the actuator filters
# the reference.
kind: closed_loop           # experiment kind (experiments/src/kinds/control_kinds.cc)
figure: fig10               # which chapter figure this run draws
title: "Fig. 10: closed-loop proportional control, sinusoidal reference"
seed: 1                     # run seed (sensor noise); override with --seed
duration: 20.0              # simulated time [s]
sampling_period: 0.001      # controller period [s] (the PC with A/D and D/A), multiple of the plant step
plant:
  model: electro_hydraulic  # the physical plant with its default parameters
sensors:
  position_resolution: 5.0e-6  # [m] position quantisation
  position_noise_std: 1.0e-5   # [m] position noise (Gaussian)
  velocity_mode: derivative    # piston speed by filtered differentiation of the measured position
  velocity_filter_cutoff_hz: 30.0  # [Hz]
  omega_noise_std: 1.0         # [rpm] motor-speed noise
reference:
  type: sine                # sinusoidal reference (Fig. 10a)
  offset: 0.10              # [m] mid-stroke
  amplitude: 0.08           # [m] most of the stroke, inside it
  frequency: 0.25           # [Hz] well inside the 0-1 Hz range of section 5.1
controller:
  type: proportional        # the coarse P controller of Fig. 5
  gain: 7.0e4               # [rpm/m]
  saturation_rpm: 3000.0    # [rpm]
analysis:
  t_start: 4.0              # [s] analyse after the first period
  still_speed: 1.0e-4       # [m/s] |v| at or below this: the piston stands still
  turning_rpm: 50.0         # [rpm] |ω| from which the pump counts as turning
  min_still_duration: 0.01  # [s] shortest still interval counted
  dead_zone_margin_rpm: 60.0  # [rpm] tolerance on "inside the dead zone" (pressure build-up lag)
  sweep_duration: 32.0      # [s] the sweep that measures this plant's dead zone
bandwidth:                  # closed-loop frequency response: one small sine run per frequency
  frequencies: [0.1, 0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8]  # [Hz] ascending; the first normalises
  offset: 0.10              # [m] mid-stroke
  amplitude: 0.02           # [m] small: below the 0.2 m/s speed limit up to ~1.6 Hz (no rate limiting)
  settle: 3.0               # [s] transient left out of the fit
  periods: 2                # periods fitted per frequency
claims:
  - {claim: "the piston follows its reference signal with ... high tracking errors (max, % of stroke)", metric: error_max_abs_percent, min: 5, max: 25}
  - {claim: "as the pump dead-zone is large for positive speeds, there is a larger delay ... resulting in high errors", metric: error_asymmetry_ratio, min: 1.05}
  - {claim: "on the contrary, as negative dead-zone is shorter, the system responds faster and the error signal decreases", metric: error_rms_asymmetry_ratio, min: 1.05}
  - {claim: "there is a set of operating regions where, although the pump rotates, the piston does not move", metric: still_intervals_count, min: 4}
  - {claim: "when the pump operates into the dead-zone ... no pressure difference on the piston to move it", metric: still_fraction_inside_dead_zone, min: 0.95}
  - {claim: "for higher frequency values [than 1 Hz], the actuator begins filtering the reference signal; closed-loop bandwidth near 1 Hz (prototype) [Hz]", metric: bandwidth_hz, min: 0.7, max: 1.4}
