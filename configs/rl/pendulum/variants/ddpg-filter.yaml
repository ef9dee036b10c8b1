# DDPG with the MPC safety filter (control/safety_filter.h) on top of configs/rl/pendulum/ddpg.yaml.
train:
  safety_filter: true
