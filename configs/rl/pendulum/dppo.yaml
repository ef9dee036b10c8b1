# Pendulum-v1, DPPO: synchronous PPO over worker threads.
ppo:
  gamma: 0.98              # discount, as the off-policy learners'
