# Pendulum-v1, DDPG: overrides of the defaults in src/rl/rl_config.h (docs/rl.md lists them).
off_policy:
  gamma: 0.98              # discount; rl-baselines3-zoo's Pendulum value
