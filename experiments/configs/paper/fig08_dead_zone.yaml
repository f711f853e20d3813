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
# Claims: `quote` is the chapter's words (chapter line `line`), `claim` what is tested. Ranges come from
# the words, not from our numbers: the edges are read from an experimental curve to the nearest 100 rpm,
# so each is allowed 60 rpm (a bit more than half of that step) and their sum (the asymmetry, 200 rpm in
# the chapter) the two tolerances added, 80 .. 320 rpm; "slightly more" fluid in one direction: a slope
# ratio above 1.02 (a difference one sees on the figure) and below 1.3 (not more than "slightly"); the
# "hysteresis effect out of the dead-zone": a speed gap between the branches of at least 1% of the 0.2 m/s
# full scale; the holds from rest: no motion at the stated edges, motion 50 rpm beyond them.
claims:
  - claim: "the dead zone's lower edge is at -700 rpm [rpm]"
    quote: "The curve shows an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: dead_zone_lower_rpm
    min: -760
    max: -640
  - claim: "the dead zone's upper edge is at +900 rpm [rpm]"
    quote: "The curve shows an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: dead_zone_upper_rpm
    min: 840
    max: 960
  - claim: "the dead zone is asymmetric, larger for positive speeds (upper + lower edge, 200 rpm in the chapter) [rpm]"
    quote: "As the pump dead-zone is large for positive speeds"
    line: 354
    metric: dead_zone_asymmetry_rpm
    min: 80
    max: 320
  - claim: "the characteristic shows hysteresis out of the dead zone (largest speed gap between the rising and falling branches at the same pump speed) [m/s]"
    quote: "and it displays a hysteresis effect out of the dead-zone"
    line: 320
    metric: branch_speed_gap_max_m_per_s
    min: 0.002
  - claim: "out of the dead zone the pump sends slightly more fluid in one direction (steeper over shallower slope, either direction)"
    quote: "Out of the dead-zone, the inclination of the two lines shows that the pump debits slightly more hydraulic fluid when rotating in one direction than rotating to the other."
    line: 320
    metric: slope_ratio_larger_to_smaller
    min: 1.02
    max: 1.3
  - claim: "held from rest at -700 rpm (the lower edge) the piston does not move"
    quote: "an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: hold_minus_700_rpm_moves
    max: 0
  - claim: "held from rest at +900 rpm (the upper edge) the piston does not move"
    quote: "an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: hold_plus_900_rpm_moves
    max: 0
  - claim: "held from rest at -750 rpm (50 rpm beyond the lower edge) the piston moves"
    quote: "an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: hold_minus_750_rpm_moves
    min: 1
  - claim: "held from rest at +950 rpm (50 rpm beyond the upper edge) the piston moves"
    quote: "an asymmetric dead-zone localized between the pump speed values of -700 r.p.m. and +900 r.p.m."
    line: 320
    metric: hold_plus_950_rpm_moves
    min: 1
# Checks of the rig specification the plant was built to (the chapter states no speeds for Fig. 8).
setup_checks:
  - claim: "about +0.2 m/s at +3000 rpm [m/s]"
    source: "rig specification of the prototype (nf/control/electro_hydraulic_params.h)"
    metric: v_at_max_omega_m_per_s
    min: 0.18
    max: 0.22
  - claim: "about -0.23 m/s at -3000 rpm [m/s]"
    source: "rig specification of the prototype (nf/control/electro_hydraulic_params.h)"
    metric: v_at_min_omega_m_per_s
    min: -0.25
    max: -0.21
