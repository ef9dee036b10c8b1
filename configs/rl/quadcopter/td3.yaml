# quadcopter, TD3: td3_defaults() with the exploration of every off-policy learner here (0.02 of
# the half input range, see configs/rl/quadcopter/plcbc.yaml).
off_policy:
  noise_std: 0.02
  random_steps: 1000
  learning_starts: 1000
