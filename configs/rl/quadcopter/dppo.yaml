# quadcopter, DPPO: 4 workers, one episode each per synchronous update.
ppo:
  workers: 4
