# traffic, SP+DDPG: the actor is first regressed on explicit-MPC (observation, action) pairs.
supervised:
  rollout_episodes: 10
  sampled_states: 2000
