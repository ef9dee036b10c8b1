# quadcopter, DDPG: overrides of the defaults in src/rl/rl_config.h (docs/rl.md lists them).
# Exploration 0.02 of the half input range, as for PLCBC (configs/rl/quadcopter/plcbc.yaml):
# the same noise for every off-policy learner.
off_policy:
  noise_std: 0.02
  random_steps: 1000
  learning_starts: 1000
