# Fig. 18 (section 7.1): the square wave of Fig. 17 with the feedforward loop added: omega_ref = sat(omega_p +
# omega_comp), omega_comp = h(y_ref, y, v) from the fuzzy inverse model identified in section 6 (the Fig. 15
# model), without learning. The model has learned from the P-controlled data of Fig. 13 what pump speed holds
# the piston at the edge of the dead zone, so the compensation pushes the piston out of it.
kind: learning_control      # experiment kind (experiments/src/kinds/learning_control_kinds.cc)
figure: fig18               # which chapter figure this run draws
title: "Fig. 18: P plus the initial inverse model, no learning"
duration: 16.0              # [s] simulated: two periods (without learning the loop is periodic)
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
  mode: model               # omega_ref = sat(omega_p + omega_comp); the model stays as loaded
  gain: 7.0e4               # P [rpm/m], the rig's proportional gain (as in figs. 10, 11, 13)
  saturation_rpm: 3000.0    # [rpm] command limit, the motor's +-3000 rpm
model:
  from: fig15_gd_tuning.yaml  # the identification run (in-process) whose model.json is the initial inverse model
  name: model.json          # that run's model file
p_only_reference:
  run: true                 # also run P only on the same scenario (trace_p_only.csv): the reference offsets
analysis:
  end_window_s: 0.05        # [s] the plateau end error is the mean error over the plateau's last 50 ms, >= 0
  step_threshold_m: 1.0e-6  # [m] a change of y_ref larger than this between samples is a step, > 0
  offset_fraction: 0.1      # the offset is gone when every later plateau end error is below 10% of P only, (0, 1)
claims:
  - {claim: "the compensator eliminates [most of] the error signal in the superior part of the reference (upper offset / P only)", metric: last_upper_error_over_p_only, max: 0.5}
  - {claim: "with the initial model the offset is smaller than with P only (lower plateaus, offset / P only)", metric: last_lower_error_over_p_only, max: 1.0}
