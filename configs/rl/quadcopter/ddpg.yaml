# quadcopter, DDPG: overrides of the defaults in src/rl/rl_config.h (docs/rl.md lists them).
off_policy:
  noise_std: 0.02          # exploration of every off-policy learner here (0.05 leaves the domain)
