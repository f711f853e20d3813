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
analysis:
  sweep_duration: 32.0      # [s] a ±3000 rpm sweep of the same plant measures its dead zone's sides (>= 20)
# Claims: `quote` is the chapter's words (chapter line `line`). Ranges from the words: "moves more to one
# direction than to the other": a net drift of at least 1% of the 0.2 m course per period (visible on
# Fig. 9b); "after some sinusoidal periods": more than one and at most ten; the cause, "the asymmetry of
# the dead-zone, sending more fluid for one pump speed direction": the drift goes towards the side where
# this plant's dead zone (measured on the sweep of analysis.sweep_duration) is shorter.
claims:
  - claim: "the piston moves more to one direction than to the other (net drift per period) [mm]"
    quote: "We can observe in Fig. 9b that the piston moves more to one direction than to the other."
    line: 326
    metric: drift_abs_per_period_mm
    min: 2
  - claim: "after some periods the piston halts at an end of its 0.20 m course"
    quote: "after some sinusoidal periods, the piston halts at the end of its course of 0.20m"
    line: 326
    metric: ended_at_end_stop
    min: 1
  - claim: "it takes some periods (more than one, at most ten) to reach the end"
    quote: "after some sinusoidal periods, the piston halts at the end of its course of 0.20m"
    line: 326
    metric: periods_to_end_stop
    min: 2
    max: 10
  - claim: "the drift goes towards the direction of the shorter dead-zone side, where the pump sends more fluid (1 = yes)"
    quote: "This behavior is mainly caused by the nonlinear characteristic with the asymmetry of the dead-zone, sending more fluid for one pump speed direction than to the other."
    line: 326
    metric: drift_towards_shorter_dead_zone_side
    min: 1
