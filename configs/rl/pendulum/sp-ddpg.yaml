# Pendulum-v1, SP+DDPG: the actor is first regressed on explicit-MPC (observation, action) pairs.
off_policy:
  gamma: 0.98              # discount, as DDPG's
