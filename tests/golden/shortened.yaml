# The shortened form of every shipped config, as run by tests/experiments/golden_runs_test.cc: per config
# (by file stem), the --set overrides applied to it. The test copies experiments/configs/ with these
# overrides applied into a temporary folder and runs the copies, so that nested runs (`from:`) use the
# shortened configs too. Every config in experiments/configs/paper/ and experiments/configs/compare/
# (except the `_` bases; the `_` configs that are whole experiments, run only nested, too) must have an
# entry. Changing an entry changes the golden metrics: regenerate them
# (tests/golden/README.md).
paper:
  fig08_dead_zone: [duration=24, hold.duration=1.0]
  fig09_open_loop_drift: [duration=8]
  fig10_p_control_sine: [duration=8, analysis.sweep_duration=20, "bandwidth.frequencies=[0.2, 1.0]",
                         bandwidth.settle=1.0, bandwidth.periods=1]
  fig11_dead_zone_zoom: [duration=8, "trace_window=[4.0, 6.0]"]
  fig13_training_data: [train.duration=12, test.duration=6]
  _fig13_noise_free: [train.duration=12, test.duration=6]
  fig14_cluster_init: []
  fig15_gd_tuning: [learners.1.options.max_epochs=3]
  fig17_p_only: [duration=8]
  fig18_inverse_model_no_learning: [duration=8]
  fig20_learning_slow: [duration=8]
  fig21_learning_fast: [duration=8]
  generalisation_learned_model: [duration=6]
compare:
  fel_sampling_period: ["seeds={first: 1, count: 1}"]
  inverse_model: ["seeds={first: 1, count: 1}"]
  online_learners_fel: ["seeds={first: 1, count: 1}"]
  plant_physics: ["seeds={first: 1, count: 2}", scenarios.1.set.duration=6.0]
