# Fig. 15 (section 6): the Fig. 14 initial model (cluster-based, section 4.2) fine-tuned by the
# neuro-fuzzy gradient-descent algorithm of section 4.4, eq. (35), with K = 50 iterations and learning
# rate alpha = 0.8, on the Fig. 13 training set; measured on the test set (prediction.csv: t, omega,
# omega_hat). Writes model.json: the initial inverse model of the learning-control runs (figs. 17+).
kind: identification        # experiment kind (experiments/src/kinds/identification_kinds.cc)
figure: fig15               # which chapter figure this run draws
title: "Fig. 15: the inverse model after gradient-descent tuning, on the test set"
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
  - {name: cluster}         # stage 0: the Fig. 14 model, eqs. (8)-(13)
  - name: gd                # stage 1: eq. (35), per-sample updates in data order
    options:
      alpha: 0.8            # learning rate alpha (dimensionless, (0, 2) for stability)
      max_epochs: 50        # K, passes over the training data (>= 1)
      mode: sequential      # sequential | shuffled | batch
claims:
  - {claim: "the neuro-fuzzy tuning reduces the error signal to about 10% (test NRMSE, % of the omega range)", metric: test.nrmse_percent, max: 12}
  - {claim: "the tuned model (Fig. 15) has a smaller test error than the initial model (Fig. 14): NRMSE ratio below", metric: test_nrmse_last_over_first_stage, max: 0.9}
  - {claim: "regions with few examples keep high inference errors after tuning (rules with almost no data)", metric: num_sparse_rules, min: 1}
