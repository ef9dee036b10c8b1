# quadcopter, SP+DDPG: the actor is first regressed on explicit-MPC (observation, action) pairs.
supervised:
  rollout_episodes: 10
  sampled_states: 2000
off_policy:
  noise_std: 0.02  # as for PLCBC (configs/rl/quadcopter/plcbc.yaml): the same noise for every off-policy learner
