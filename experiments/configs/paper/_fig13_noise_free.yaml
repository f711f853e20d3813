# The Fig. 13 acquisition without sensor noise: no position noise or quantisation and no motor-speed
# noise, the same references (same seeds). Fig. 14 identifies and tests the same chain on it (section 6:
# errors "as a consequence of noise presence in acquired signals y and v"). Its name starts with "_":
# `nfdrive reproduce` does not run it on its own.
base: fig13_training_data.yaml
title: "Fig. 13 acquisition without sensor noise (for Fig. 14)"
sensors:
  position_resolution: 0.0  # [m] no quantisation
  position_noise_std: 0.0   # [m] no position noise
  omega_noise_std: 0.0      # [rpm] no motor-speed noise
claims: []                  # the checks are Fig. 13's
setup_checks: []
