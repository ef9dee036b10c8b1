# TD3 with the MPC safety filter (control/safety_filter.h) on top of configs/rl/pendulum/td3.yaml.
train:
  safety_filter: true
