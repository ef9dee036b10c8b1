# Pendulum-v1, DPPO: 4 workers, one 200-step episode each per synchronous update.
ppo:
  workers: 4
  gamma: 0.98
