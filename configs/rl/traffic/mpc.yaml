# traffic, explicit MPC baseline: nothing learns; only evaluation settings apply.
train:
  eval_episodes: 5
