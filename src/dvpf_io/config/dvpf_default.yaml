# DVPF default configuration (equal to the built-in defaults; see dvpf/io/config.hpp).
# Copy and edit; every key is optional and unknown keys are rejected.

# The 4D lattice: a 5 m x 5 m x 2 m arena, 0.152 m cells in x and y, 0.10 m in z (vertical
# speeds are about half the horizontal ones; similar per-step motion in cells on every axis
# keeps the learned expected velocity aligned, see default_lattice_spec()), 16 yaw bins.
lattice:
  x: {min_m: -2.5, max_m: 2.5, bins: 34}
  y: {min_m: -2.5, max_m: 2.5, bins: 34}
  z: {min_m: 0.0, max_m: 2.0, bins: 21}
  yaw_bins: 16

# Filter and resampling step: 16 Hz, so 2.4 m/s moves about one cell per step (the
# transition kernels span one cell in each direction).
dt_s: 0.0625

observation:
  sigma_fraction: 0.5   # observation standard deviation, fraction of a cell

demonstrations:
  command_sampling: zero_order_hold   # or step_average

training:
  optimizer: adam      # or sgd
  epochs: 30
  batch_size: 64
  learning_rate: 0.05
  lr_decay: 0.93
  seed: 1
  init_stddev: 0.1
  # Weight of the first-moment term of the loss (core::TransitionLoss): matches the predicted
  # mean displacement to the observed one. 0 is the paper's squared belief loss alone.
  moment_weight: 5
  # Weight of the cross-entropy term (core::TransitionLoss): the next state's memberships under
  # the predicted belief, the log-likelihood the metrics report. 0 leaves it out.
  likelihood_weight: 0
  # Speed-scaled kernels (core::speed_scaled_kernel): T_j is the response to a command of one
  # cell per step, a slower command moves that fraction of it. false is the paper's model,
  # whose expected motion does not depend on the commanded speed.
  speed_scaled: false
  # Steps with translational speed < min_speed_mps and |yaw rate| < min_yaw_rate_radps are
  # not trained on (resting on the floor: the executed "velocity" is sensor noise). 0 keeps all.
  min_speed_mps: 0.05
  min_yaw_rate_radps: 0.05
