# Fig. 20 (section 7.1): the Fig. 18 loop with the learning mechanism at a low rate, alpha = 0.0005: the rules
# that hold the piston integrate the proportional command (eq. 37), so the pump speed on a plateau where the
# piston sticks rises slowly until the piston leaves the dead zone, and the error falls. Writes model_final.json.
kind: learning_control      # experiment kind (experiments/src/kinds/learning_control_kinds.cc)
figure: fig20               # which chapter figure this run draws
title: "Fig. 20: learning with a low rate (alpha = 0.0005)"
duration: 40.0              # [s] simulated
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
  mode: learning            # omega_ref = sat(omega_p + omega_comp) and eq. (37) after every control step
  gain: 7.0e4               # P [rpm/m], the rig's proportional gain (as in figs. 10, 11, 13)
  saturation_rpm: 3000.0    # [rpm] command limit, the motor's +-3000 rpm
  learners:                 # one learner step, the online learner: gd = eq. (37), omega_l += alpha omega_p d_l / sum d
    - name: gd
      options: {alpha: 0.0005}   # learning rate alpha (dimensionless, > 0)
  activation: previous      # eq. (37) pairs omega_p(k) with the activation of the rules that produced the
                            # compensation being judged (the "anterior activation degree"): previous | current
  freeze_when_saturated: true  # no adaptation on steps whose command was clipped at +-saturation_rpm (anti-windup)
  max_abs_conclusion_rpm: 30000.0  # [rpm] divergence guard: a conclusion beyond this (or NaN) stops learning
                            # and the last good model is kept (10x the command range), > 0
  snapshot_period_steps: 1  # last-good-model snapshot after every accepted update, >= 1
model:
  from: fig15_gd_tuning.yaml  # the identification run (in-process) whose model.json is the initial inverse model
  name: model.json          # that run's model file
p_only_reference:
  run: true                 # also run P only on the same scenario: the reference offsets for the metrics
analysis:
  end_window_s: 0.05        # [s] the plateau end error is the mean error over the plateau's last 50 ms, >= 0
  step_threshold_m: 1.0e-6  # [m] a change of y_ref larger than this between samples is a step, > 0
  offset_fraction: 0.1      # the offset is gone when every later plateau end error is below 10% of P only, (0, 1)
# Claims: `quote` is the chapter's words (chapter line `line`). Ranges from the words: "slowly increases
# the pump speed": the pump speed's magnitude at the end of the last plateau of a side at least 10% above
# its value at the end of the first, whatever its sign (the chapter speaks of the speed's magnitude);
# "reducing the error signal": the last plateau's offset at least 10% below the first's; "conduct the
# piston to the reference position": the last offset below 10% of P only's (the offset_fraction).
claims:
  - claim: "the learning slowly increases the pump speed (upper plateaus: |pump speed| at the plateau end, last / first)"
    quote: "As the learning mechanism begins to actuate, the system slowly increases the pump speed, as verified in Fig. 20b, to send fluid to the hydraulic circuit and so move the piston."
    line: 460
    metric: upper_end_abs_omega_last_over_first
    min: 1.1
  - claim: "... (lower plateaus)"
    quote: "As the learning mechanism begins to actuate, the system slowly increases the pump speed, as verified in Fig. 20b, to send fluid to the hydraulic circuit and so move the piston."
    line: 460
    metric: lower_end_abs_omega_last_over_first
    min: 1.1
  - claim: "the error falls as the rules are adjusted (upper plateaus: last / first end error)"
    quote: "adjust the model rules, and then conduct the piston to the reference position reducing the error signal as shown in Fig. 20c"
    line: 460
    metric: upper_end_error_last_over_first
    max: 0.9
  - claim: "... (lower plateaus)"
    quote: "adjust the model rules, and then conduct the piston to the reference position reducing the error signal as shown in Fig. 20c"
    line: 460
    metric: lower_end_error_last_over_first
    max: 0.9
  - claim: "the learning conducts the piston to the reference (last upper offset / P only)"
    quote: "The pump increases its speed until its magnitude becomes sufficient to remove the actuator out of the dead-zone, adjust the model rules, and then conduct the piston to the reference position"
    line: 460
    metric: last_upper_error_over_p_only
    max: 0.1
  - claim: "... (last lower offset / P only)"
    quote: "The pump increases its speed until its magnitude becomes sufficient to remove the actuator out of the dead-zone, adjust the model rules, and then conduct the piston to the reference position"
    line: 460
    metric: last_lower_error_over_p_only
    max: 0.1
