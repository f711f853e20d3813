# Generalisation (section 8: "learning and generalization properties to quite different movements than
# those presented during the training stage"): the model learned online in Fig. 21 (model_final.json of that
# run), without further learning, on references it was not trained on — a sine, a triangle and steps to
# levels other than the square wave's 0.03 / 0.17 m. Each reference runs three times: P only, the initial
# Fig. 15 model (baseline) and the learned model. trace_<reference>_<variant>.csv per run.
kind: learning_control      # experiment kind (experiments/src/kinds/learning_control_kinds.cc)
figure: generalisation      # draws one row per reference
title: "Generalisation: the learned inverse model on references not used in training"
duration: 20.0              # [s] simulated, per reference and variant
seed: 1                     # run seed (sensor noise; passed to the nested fig15 -> fig13 runs); --seed overrides
sampling_period: 0.001      # control period T [s] (the PC with A/D and D/A), a multiple of the plant's 1e-4 s step.
                            # With eq. (37) the conclusions integrate alpha * omega_p once per period, so the
                            # learning speed per second is alpha / T: the chapter does not state its T
plant:
  model: electro_hydraulic  # the physical plant with its default parameters (nf/control/electro_hydraulic_params.h)
  initial_position: 0.10    # [m] at rest mid-stroke
sensors:
  position_resolution: 5.0e-6  # [m] position quantisation
  position_noise_std: 1.0e-5   # [m] position noise (Gaussian)
  velocity_mode: derivative    # piston speed by filtered differentiation of the measured position
  velocity_filter_cutoff_hz: 30.0  # [Hz]
  omega_noise_std: 1.0         # [rpm] motor-speed noise
reference:                  # the main reference (unused by the generalisation runs; kept inside the stroke)
  type: constant
  value: 0.10               # [m]
controller:
  mode: model               # the learned model as a fixed feedforward (no learning in these runs)
  gain: 7.0e4               # P [rpm/m], the rig's proportional gain (as in figs. 10, 11, 13)
  saturation_rpm: 3000.0    # [rpm] command limit, the motor's +-3000 rpm
model:
  from: fig21_learning_fast.yaml  # the learning run (in-process) whose final model is tested here
  name: model_final.json    # the model at the end of that run
generalisation:
  baseline_name: model_initial.json  # the Fig. 15 model that run started from (saved by it)
  references:
    - name: sine
      reference: {type: sine, offset: 0.10, amplitude: 0.06, frequency: 0.2}       # [m], [m], [Hz]
    - name: triangle
      reference: {type: triangle, offset: 0.10, amplitude: 0.06, frequency: 0.15}  # [m], [m], [Hz]
    - name: steps
      reference: {type: steps, times: [0.0, 3.0, 6.0, 9.0, 12.0, 15.0, 18.0], values: [0.06, 0.13, 0.09, 0.15, 0.05, 0.11, 0.08]}  # [s], [m]: levels picked once, none on the training levels
# Claims: `quote` is the chapter's words (chapter line `line`). Ranges from the words: the learned model
# "generalizing its acquired knowledge for new trajectories" and "improving the ... tracking performance":
# on each new reference its RMS error at least 10% below the initial model's, and at least 10% below P
# only's on every reference (so that a difference inside the run-to-run spread does not count).
claims:
  - claim: "the knowledge acquired online generalises to a new trajectory: sine (RMS error, learned / initial model)"
    quote: "The results show that the controller is capable of generalizing its acquired knowledge for new trajectories"
    line: 40
    metric: references.sine.model_over_baseline_rms_ratio
    max: 0.9
  - claim: "... triangle"
    quote: "The results show that the controller is capable of generalizing its acquired knowledge for new trajectories"
    line: 40
    metric: references.triangle.model_over_baseline_rms_ratio
    max: 0.9
  - claim: "... steps"
    quote: "The results show that the controller is capable of generalizing its acquired knowledge for new trajectories"
    line: 40
    metric: references.steps.model_over_baseline_rms_ratio
    max: 0.9
  - claim: "on movements quite different from the training ones the learned model tracks better than P only (worst RMS error ratio, learned / P only)"
    quote: "the ability of the implemented neuro-fuzzy controller in performing learning and generalization properties to quite different movements than those presented during the training stage"
    line: 478
    metric: worst_model_over_p_only_rms_ratio
    max: 0.9
