# dvpf_reward_net parameters (--params). Every key is optional; these are the defaults.
# Command-line flags override them.
train:
  gradient: fixed-point      # or held-fixed (the paper's Algorithm 1)
  forward_sweeps: 100        # fixed-point: VI sweeps per update (stops at the tolerance)
  adjoint_sweeps: 100        # fixed-point: adjoint iterations per update
  soft_temperature: 0.0      # > 0: soft backup (training and evaluate-goal)
  epochs: 40
  learning_rate: 0.01
  hidden: 8
  reward_bound: 5.0
  temperature: 1.0
  chunk_steps: 64
  sweeps_per_trajectory: 1
  gamma: 0.95
  seed: 1
task:
  dt_s: 0.24
  move_probability: 0.9
  clouds_per_world: 1
  demos_per_world: 1
  map_resolution_m: 0.1
  downsample_leaf_m: 0.05
evaluate:
  starts: 4
  solve_sweeps: 300
  vanilla_epochs: 20
