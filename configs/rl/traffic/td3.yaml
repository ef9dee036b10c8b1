# traffic, TD3: td3_defaults() with DDPG's warm-up.
off_policy:
  random_steps: 1000
  learning_starts: 1000
