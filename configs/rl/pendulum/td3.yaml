# Pendulum-v1, TD3 (Fujimoto et al. 2018): td3_defaults() (two critics, policy delay 2, target
# smoothing 0.2 clipped at 0.5) with the pendulum's settings of DDPG (gamma 0.98 as in
# rl-baselines3-zoo's Pendulum settings, a short random warm-up).
off_policy:
  gamma: 0.98
  random_steps: 1000
  learning_starts: 1000
