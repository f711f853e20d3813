# Fig. 14 (section 6): the initial fuzzy inverse model of the actuator, omega = h(y_ref, y, v), extracted
# by the cluster-based algorithm of section 4.2 (eqs. 8-13) from the Fig. 13 training set, and measured
# against the measured pump speed on the test set (prediction.csv: t, omega, omega_hat).
# Writes model.json (with coverage diagnostics: sum_k d_l(k) per rule, rules with almost no data).
kind: identification        # experiment kind (experiments/src/kinds/identification_kinds.cc)
figure: fig14               # which chapter figure this run draws
title: "Fig. 14: cluster-based initial inverse model on the test set"
seed: 1                     # run seed (passed to the Fig. 13 acquisition run)
data:
  from: fig13_training_data.yaml   # the acquisition run that writes the two tables (run in-process)
  train: train.csv          # training table of that run: t, y_ref, omega, v, y
  test: test.csv            # test table (other reference seed), never seen by the learners
  decimation: 1             # use every k-th training sample (>= 1; 1: all 60,000)
inputs: [y_ref, y, v]       # [m], [m], [m/s]: reference, position, piston speed
output: omega               # [rpm] pump speed, the inverse model's output
output_unit: rpm            # unit suffix of the error metrics
model:
  sets: [7, 11, 7]          # Gaussian sets per input: 7 for y_ref, 11 for y, 7 for v (539 rules)
  shape: gaussian           # eq. (1)
  width_fraction: 0.6       # width = 60% of each partition interval (dimensionless, > 0)
  t_norm: product           # firing strength d_l = product of memberships (eq. 27)
learners:                   # the chain (each learner starts from the previous model)
  - {name: cluster}         # eqs. (8)-(13), one pass over the data
analysis:                   # errors by operating region, on the test set
  dead_zone_rpm: [-700, 900]  # [rpm] the chapter's dead zone (Fig. 8): a test sample whose measured pump
                            # speed lies inside is "in the dead zone"; [lower, upper], lower < upper
  few_examples_fraction: 0.1  # the tenth of the test samples with the least training data around them
                            # (sum_l phi_l(x) x rule l's firing over the training set) lies "in a region
                            # with few examples", (0, 1)
noise_free_data:            # the same chain on the Fig. 13 acquisition without sensor noise (same references)
  from: _fig13_noise_free.yaml  # that acquisition run (in-process); same keys as data
  train: train.csv
  test: test.csv
  decimation: 1
# Claims: `quote` is the chapter's words (chapter line `line`). Ranges from the words: "high errors for
# some operating regions": a largest test error of at least 20% of the pump-speed range, twice the "about
# 10%" the tuning reaches (Fig. 15); a cause of errors ("caused mainly by") must show: the RMS error where
# it acts at least 10% above the RMS error elsewhere, or, for noise, at least 10% lower without it.
# "Regions with few examples": the tenth of the test samples with the least training data around
# them (analysis.few_examples_fraction); "into the dead-zone": test samples whose
# measured pump speed lies between the chapter's -700 and +900 rpm.
claims:
  - claim: "high errors for some operating regions (largest test error, % of the pump-speed range)"
    quote: "Through the error signal displayed in Fig. 14b, we can observe that there are high errors for some operating regions."
    line: 394
    metric: test.max_error_percent_of_range
    min: 20
  - claim: "there are domain regions with few or no examples (rules with almost no data)"
    quote: "those domain regions where a small number or even no examples were acquired"
    line: 396
    metric: num_sparse_rules
    min: 1
  - claim: "... and the errors are higher there (RMS test error in regions with few examples / elsewhere)"
    quote: "those domain regions where a small number or even no examples were acquired, because there was not enough information to extract a representative rule set for those regions"
    line: 396
    metric: test_few_examples_errors.inside_over_outside
    min: 1.1
  - claim: "inside the dead zone the model gives higher prediction errors (RMS test error with the pump speed inside -700 .. +900 rpm / outside)"
    quote: "when the actuator operates into the dead-zone, it cannot be defined an inverse functional relation and the model generates high prediction errors"
    line: 398
    metric: test_dead_zone_errors.inside_over_outside
    min: 1.1
  - claim: "sensor noise in y and v causes errors (test NRMSE identified and tested on a noise-free acquisition / on the noisy one)"
    quote: "other errors appear as a consequence of noise presence in acquired signals *y* and *v*"
    line: 400
    metric: noise_free_over_noisy_test_nrmse
    max: 0.9
    why: "the chapter does not give its sensors' noise; the simulated position and speed noise is a small assumed level, and the test error is dominated by the dead zone and the sparsely covered regions, which noise-free data do not change"
setup_checks:
  - claim: "the initial inverse model has 7 x 11 x 7 = 539 rules"
    quote: "The fuzzy model is composed of 7 membership functions attributed to the reference signal $y_{ref}$, 11 membership functions to the piston position signal $y$, and 7 membership functions attributed to the piston speed $v$."
    line: 386
    metric: rules
    min: 539
    max: 539
