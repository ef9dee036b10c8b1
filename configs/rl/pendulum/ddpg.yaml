# Pendulum-v1, DDPG: overrides of the defaults in src/rl/rl_config.h (docs/rl.md lists them).
# gamma 0.98 as in rl-baselines3-zoo's Pendulum settings; a short random warm-up.
off_policy:
  gamma: 0.98
  random_steps: 1000
  learning_starts: 1000
