# plcbc without the MPC safety filter, on top of configs/rl/pendulum/plcbc.yaml (which has it).
train:
  safety_filter: false
