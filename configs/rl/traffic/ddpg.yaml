# traffic, DDPG: overrides of the defaults in src/rl/rl_config.h (docs/rl.md lists them).
off_policy:
  random_steps: 1000
  learning_starts: 1000
