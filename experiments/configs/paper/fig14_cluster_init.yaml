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
claims:
  - {claim: "an initial inverse model of 7 x 11 x 7 = 539 rules", metric: rules, min: 539, max: 539}
  - {claim: "high errors for some operating regions: the largest test error is above [% of the omega range]", metric: test.max_error_percent_of_range, min: 20}
  - {claim: "domain regions where a small number or even no examples were acquired (rules with almost no data)", metric: num_sparse_rules, min: 1}
  - {claim: "the cluster model generalises: test R^2 at least", metric: test.r2, min: 0.5}
