# plcbc with the MPC safety filter (control/safety_filter.h) on top of configs/rl/quadcopter/plcbc.yaml.
train:
  safety_filter: true
