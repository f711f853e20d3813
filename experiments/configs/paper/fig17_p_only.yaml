# Fig. 17 (section 7.1): the actuator under the proportional controller alone (no compensation), square-wave
# reference. The piston stops as soon as |P e| falls inside the pump's dead zone, leaving an offset between
# reference and position on every plateau; the dead zone is asymmetric (about -700 / +900 rpm, Fig. 8), so
# the offset is larger on the upper plateaus than on the lower ones (Fig. 17b).
kind: learning_control      # experiment kind (experiments/src/kinds/learning_control_kinds.cc)
figure: fig17               # which chapter figure this run draws
title: "Fig. 17: proportional control only, square-wave reference"
duration: 16.0              # [s] simulated: two periods (P only is periodic from the first step on)
seed: 1                     # run seed (sensor noise; passed to the nested fig15 -> fig13 runs); --seed overrides
sampling_period: 0.001      # control period T [s] (the PC with A/D and D/A), a multiple of the plant's 1e-4 s step.
                            # With eq. (37) the conclusions integrate alpha * omega_p once per period, so the
                            # learning speed per second is alpha / T: the chapter does not state its T
plant:
  model: electro_hydraulic  # the physical plant with its default parameters (nf/control/electro_hydraulic_params.h)
  initial_position: 0.03    # [m] at rest on the lower level, so that every step of the square wave has the same size
sensors:
  position_resolution: 5.0e-6  # [m] position quantisation
  position_noise_std: 1.0e-5   # [m] position noise (Gaussian)
  velocity_mode: derivative    # piston speed by filtered differentiation of the measured position
  velocity_filter_cutoff_hz: 30.0  # [Hz]
  omega_noise_std: 1.0         # [rpm] motor-speed noise
reference:
  type: square              # the square-wave position reference of section 7.1, inside the 0.2 m stroke
  offset: 0.10              # [m] centre
  amplitude: 0.07           # [m] levels 0.03 and 0.17 m (70% of the stroke)
  frequency: 0.125          # [Hz] 4 s plateaus: long enough for the piston to settle (or stick) on each
controller:
  mode: p_only              # P only: omega_ref = sat(P (y_ref - y)), no inverse model, no learning
  gain: 7.0e4               # P [rpm/m], the rig's proportional gain (as in figs. 10, 11, 13)
  saturation_rpm: 3000.0    # [rpm] command limit, the motor's +-3000 rpm
analysis:
  end_window_s: 0.05        # [s] the plateau end error is the mean error over the plateau's last 50 ms, >= 0
  step_threshold_m: 1.0e-6  # [m] a change of y_ref larger than this between samples is a step, > 0
  offset_fraction: 0.1      # the offset is gone when every later plateau end error is below 10% of P only, (0, 1)
# Claims: `quote` is the chapter's words (chapter line `line`). Ranges from the words: "an offset error
# signal": an offset one sees on Fig. 17a, at least 2.5% of the 0.2 m course (5 mm) on each side; the
# position "attained by the piston" is short of the reference: on every step plateau the piston ends
# short of the level (not past it) and never overshoots it by more than 1% of the step; the "asymmetric
# error evolution ... conditioned by the asymmetric dead-zone" (larger for positive speeds, line 354):
# the upper offset at least 10% larger than the lower.
claims:
  - claim: "an offset between the reference and the position the piston attains (upper plateaus) [m]"
    quote: "The results show an offset error signal between the reference position and that attained by the piston (Fig. 17a)."
    line: 432
    metric: median_abs_upper_end_error_m
    min: 0.005
  - claim: "... and on the lower plateaus [m]"
    quote: "The results show an offset error signal between the reference position and that attained by the piston (Fig. 17a)."
    line: 432
    metric: median_abs_lower_end_error_m
    min: 0.005
  - claim: "the piston stops short of the reference on every step plateau (share of the plateaus)"
    quote: "an offset error signal between the reference position and that attained by the piston"
    line: 432
    metric: short_of_level_fraction
    min: 1
  - claim: "... without passing it (largest overshoot over all steps) [% of the step]"
    quote: "an offset error signal between the reference position and that attained by the piston"
    line: 432
    metric: max_overshoot_percent
    max: 1.0
  - claim: "the error is asymmetric, larger where the dead zone is larger (upper / lower offset)"
    quote: "The asymmetric error evolution … shown in Fig. 17b is conditioned by the asymmetric dead-zone in the hydraulic circuit."
    line: 432
    metric: p_only_error_asymmetry
    min: 1.1
