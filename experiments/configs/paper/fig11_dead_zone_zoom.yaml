# Fig. 11: detail of pump speed and piston speed under P control: where the pump turns inside the
# dead zone, the piston stands still (the hydraulic part is decoupled from the electrical one).
kind: closed_loop           # experiment kind (experiments/src/kinds/control_kinds.cc)
figure: fig11               # which chapter figure this run draws
title: "Fig. 11: the dead zone decouples the hydraulic part from the electrical one"
seed: 1                     # run seed (sensor noise); override with --seed
duration: 12.0              # simulated time [s]
sampling_period: 0.001      # controller period [s]
plant:
  model: electro_hydraulic  # the physical plant with its default parameters
reference:
  type: sine                # as in Fig. 10
  offset: 0.10              # [m]
  amplitude: 0.08           # [m]
  frequency: 0.25           # [Hz]
controller:
  type: proportional        # coarse P control
  gain: 7.0e4               # [rpm/m]
analysis:
  t_start: 4.0              # [s] analyse after the first period
  still_speed: 1.0e-4       # [m/s] |v| at or below this: still
  turning_rpm: 50.0         # [rpm] |ω| from which the pump counts as turning
  min_still_duration: 0.01  # [s]
  dead_zone_margin_rpm: 60.0  # [rpm]
trace_window: [4.0, 9.0]    # [s] trace.csv holds this zoom only (metrics use the whole analysed run)
# Claims: `quote` is the chapter's words (chapter line `line`). Ranges from the words: "a set of operating
# regions": at least two per analysed reference period (one at each reversal, 2 periods); the still
# regions are the dead zone's: at least 95% of them inside it, and the pump speed while still inside the
# chapter's -700 / +900 rpm edges with the 60 rpm those edges are allowed in Fig. 8.
claims:
  - claim: "regions where the pump turns and the piston stands still (count of such intervals)"
    quote: "there is a set of operating regions where, although the pump rotates, the piston does not move"
    line: 356
    metric: still_intervals_count
    min: 4
  - claim: "the still regions lie in the dead zone's speed interval (share of the still intervals)"
    quote: "For the pump speed signal, we mark the speed interval corresponding to the dead-zone. Below, we mark the corresponding regions where the piston speed is zero."
    line: 356
    metric: still_fraction_inside_dead_zone
    min: 0.95
  - claim: "the pump speed while the piston stands still stays below the upper edge, +900 rpm [rpm]"
    quote: "an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: still_omega_max_rpm
    max: 960
  - claim: "... and above the lower edge, -700 rpm [rpm]"
    quote: "an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: still_omega_min_rpm
    min: -760
