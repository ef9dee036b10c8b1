# Pendulum-v1, TD3 (Fujimoto et al. 2018): td3_defaults() (two critics, policy delay 2, target
# smoothing 0.2 clipped at 0.5) with the pendulum's settings of DDPG.
off_policy:
  gamma: 0.98              # discount; rl-baselines3-zoo's Pendulum value
