# Fig. 9: open loop (no position controller), sinusoidal motor speed of constant amplitude and frequency.
# The piston moves more to one direction than to the other and, after some periods, halts at an end of
# its 0.20 m course.
kind: open_loop             # experiment kind (experiments/src/kinds/control_kinds.cc)
figure: fig09               # which chapter figure this run draws
title: "Fig. 9: open-loop response to a sinusoidal motor speed"
seed: 1                     # run seed (sensor noise); override with --seed
duration: 20.0              # simulated time [s]
sampling_period: 0.001      # controller (D/A) period [s]
plant:
  model: electro_hydraulic  # the physical plant with its default parameters (0.20 m stroke)
  initial_position: 0.10    # [m] start at mid-stroke
profile:                    # the motor-speed command [rpm]
  type: sine                # constant amplitude and frequency
  offset: 0.0               # [rpm] no bias: the command is symmetric
  amplitude: 2000.0         # [rpm]
  frequency: 0.5            # [Hz]
saturation_rpm: 3000.0      # [rpm] speed limit of the command
claims:
  - {claim: "the piston moves more to one direction than to the other (drift per period, mm)", metric: drift_abs_per_period_mm, min: 5}
  - {claim: "after some sinusoidal periods, the piston halts at the end of its course", metric: ended_at_end_stop, min: 1}
  - {claim: "it takes some periods (not one) to reach the end", metric: periods_to_end_stop, min: 2, max: 10}
