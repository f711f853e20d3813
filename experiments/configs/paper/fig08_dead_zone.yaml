# Fig. 8: piston speed against pump speed on a slow up-and-down sweep across ±3000 rpm.
# The dead zone (about -700 / +900 rpm), its hysteresis and the two slopes emerge from the simulated
# physics (leakage, breakaway friction, gravity load, rod-side area) and are measured on the outputs.
kind: pump_sweep            # experiment kind (experiments/src/kinds/control_kinds.cc)
figure: fig08               # which chapter figure this run draws
title: "Fig. 8: non-linear characteristic of the hydraulic circuit (pump speed vs piston speed)"
seed: 1                     # run seed (sensor noise); override with --seed
duration: 32.0              # simulated time [s]: two full sweep cycles
sampling_period: 0.001      # controller (D/A) period [s], a multiple of the plant's integration step
plant:
  model: electro_hydraulic  # the physical plant (nf/control/electro_hydraulic_params.h for every parameter)
  stroke: 20.0              # [m] a long cylinder for the sweep only: away from the end stops the dynamics
                            # do not depend on position, and a slow sweep needs more than the rig's 0.2 m
  initial_position: 10.0    # [m] start in the middle of that long stroke
sensors:
  omega_noise_std: 0.0      # [rpm] the figure plots true speeds
profile:                    # the motor-speed command [rpm]
  type: triangle            # linear up-down sweep
  offset: 0.0               # [rpm] centre
  amplitude: 3000.0         # [rpm] ±3000 rpm, the motor's limit
  frequency: 0.0625         # [Hz] one cycle every 16 s: 750 rpm/s, slow against the plant's dynamics
analysis:
  still_speed: 1.0e-4       # [m/s] |v| at or below this: the piston stands still
  sweep_min_rpm: 2000.0     # [rpm] a branch counts if it spans ±this
  slope_margin_rpm: 300.0   # [rpm] slopes are fitted beyond the dead-zone edges plus this
hold:
  speeds_rpm: [-750, -700, 900, 950]  # constant speeds held from rest (the prototype's observations)
  duration: 2.0             # [s] per hold
claims:
  - {claim: "asymmetric dead-zone localized between the pump speed values of -700 r.p.m.", metric: dead_zone_lower_rpm, min: -760, max: -640}
  - {claim: "... and +900 r.p.m.", metric: dead_zone_upper_rpm, min: 840, max: 960}
  - {claim: "the dead zone is asymmetric: larger for positive speeds (900 - 700 = 200 rpm in the chapter) [rpm]", metric: dead_zone_asymmetry_rpm, min: 100, max: 300}
  - {claim: "it displays a hysteresis effect (upper edge)", metric: hysteresis_upper_rpm, min: 20}
  - {claim: "it displays a hysteresis effect (lower edge)", metric: hysteresis_lower_rpm, min: 20}
  - {claim: "the pump debits slightly more hydraulic fluid when rotating in one direction than rotating to the other", metric: slope_ratio_negative_to_positive, min: 1.02, max: 1.3}
  - {claim: "about +0.2 m/s at +3000 rpm (prototype)", metric: v_at_max_omega_m_per_s, min: 0.18, max: 0.22}
  - {claim: "about -0.23 m/s at -3000 rpm (prototype)", metric: v_at_min_omega_m_per_s, min: -0.25, max: -0.21}
  - {claim: "no motion at -700 rpm (prototype)", metric: hold_minus_700_rpm_moves, max: 0}
  - {claim: "no motion at +900 rpm (prototype)", metric: hold_plus_900_rpm_moves, max: 0}
  - {claim: "motion at -750 rpm (prototype)", metric: hold_minus_750_rpm_moves, min: 1}
  - {claim: "motion at +950 rpm (prototype)", metric: hold_plus_950_rpm_moves, min: 1}
