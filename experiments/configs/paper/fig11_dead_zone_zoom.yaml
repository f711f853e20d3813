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
claims:
  - {claim: "a set of operating regions where, although the pump rotates, the piston does not move", metric: still_intervals_count, min: 4}
  - {claim: "we mark the speed interval corresponding to the dead-zone ... the corresponding regions where the piston speed is zero", metric: still_fraction_inside_dead_zone, min: 0.95}
  - {claim: "the pump speed while the piston stands still stays inside the dead zone: below its upper edge (chapter +900 rpm; 60 rpm allowed for the pressure build-up, as dead_zone_margin_rpm) [rpm]", metric: still_omega_max_rpm, max: 960}
  - {claim: "... and above its lower edge (chapter -700 rpm; same 60 rpm allowance) [rpm]", metric: still_omega_min_rpm, min: -760}
