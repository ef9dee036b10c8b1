# quadcopter, SP+DDPG: the actor is first regressed on explicit-MPC (observation, action) pairs.
off_policy:
  noise_std: 0.02          # exploration of every off-policy learner here
