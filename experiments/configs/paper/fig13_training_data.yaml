# Fig. 13: acquisition of the training and test sets (section 5.1): the rig under coarse P control,
# excited by multi-sine position references (amplitudes up to the 0.2 m stroke, frequencies 0-1 Hz),
# with different seeds for the training and the test set. train.csv / test.csv hold t, y_ref, omega, v, y
# as the controller saw them (sensor values).
kind: acquisition           # experiment kind (experiments/src/kinds/control_kinds.cc)
figure: fig13               # which chapter figure this run draws
title: "Fig. 13: the acquired training data set"
seed: 1                     # run seed: the training set uses it, the test set a derived one
sampling_period: 0.001      # controller period [s]
plant:
  model: electro_hydraulic  # the physical plant with its default parameters
sensors:
  position_resolution: 5.0e-6  # [m]
  position_noise_std: 1.0e-5   # [m]
  velocity_mode: derivative    # filtered differentiation of the measured position
  velocity_filter_cutoff_hz: 30.0  # [Hz]
  omega_noise_std: 1.0         # [rpm]
controller:
  type: proportional        # coarse P control, "to attenuate the nonlinear characteristic effects"
  gain: 7.0e4               # [rpm/m]
train:
  duration: 60.0            # [s] simulated
  reference:
    type: multi_sine        # sum of sines, amplitudes and frequencies drawn in the ranges below
    offset: 0.10            # [m] mid-stroke
    components: 4           # number of sines
    amplitude_range: [0.005, 0.05]   # [m] each sine's amplitude
    frequency_range: [0.02, 1.0]     # [Hz] "frequencies among 0 and 1 Hz"
    max_total_amplitude: 0.095       # [m] cap on the sum: the reference stays inside [0.005, 0.195] m
test:
  duration: 30.0            # [s] simulated
  reference:
    type: multi_sine        # same family, other seed (derived from the run seed)
    offset: 0.10            # [m]
    components: 4           # number of sines
    amplitude_range: [0.005, 0.05]   # [m]
    frequency_range: [0.02, 1.0]     # [Hz]
    max_total_amplitude: 0.095       # [m]
# Claims: `quote` is the chapter's words (chapter line `line`). "a significant part of the operating
# domain": pump speeds reaching at least half of the ±3000 rpm range on each side.
claims:
  - claim: "the training data span a significant part of the operating domain (highest pump speed) [rpm]"
    quote: "If we need to acquire some training data that characterizes a … significant part of the electro-hydraulic system's operating domain"
    line: 342
    metric: train_omega_max_rpm
    min: 1500
  - claim: "... (lowest pump speed) [rpm]"
    quote: "If we need to acquire some training data that characterizes a … significant part of the electro-hydraulic system's operating domain"
    line: 342
    metric: train_omega_min_rpm
    max: -1500
# Checks of the acquisition's settings, measured on the acquired signals. "amplitude ranging from 0 to
# 0.2m (the piston course limits)": the training reference spans at least 80% of the 0.2 m course (10%
# left at each end for the stops); "frequencies among 0 and 1Hz": at least 98% of the reference's power
# at or below 1 Hz; two different sets: the references differ somewhere by at least 1 cm.
setup_checks:
  - claim: "the training reference ranges over the piston course, 0 to 0.2 m (span of y_ref) [m]"
    quote: "we used a sinusoidal signal as the reference for piston position with its amplitude ranging from 0 to 0.2m (the piston course limits)"
    line: 366
    metric: train_y_ref_span_m
    min: 0.16
    max: 0.2
  - claim: "frequencies between 0 and 1 Hz (share of the training reference's power at or below 1 Hz, by DFT)"
    quote: "and frequencies among 0 and 1Hz"
    line: 366
    metric: train_y_ref_power_fraction_below_1hz
    min: 0.98
  - claim: "... and the same for the test reference"
    quote: "and frequencies among 0 and 1Hz"
    line: 366
    metric: test_y_ref_power_fraction_below_1hz
    min: 0.98
  - claim: "two different sets, one for training and one for testing (largest difference of the references) [m]"
    quote: "two different sets of experimental values are added to the modeling process, one set for training and the other for testing"
    line: 340
    metric: train_test_reference_max_difference_m
    min: 0.01
