# Pendulum-v1, SP+DDPG: the actor is first regressed on explicit-MPC (observation, action) pairs.
off_policy:
  gamma: 0.98
  learning_starts: 1000
supervised:
  rollout_episodes: 10
  sampled_states: 2000
