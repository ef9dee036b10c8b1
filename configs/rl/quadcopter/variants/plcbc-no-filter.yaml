# plcbc without the MPC safety filter, on top of configs/rl/quadcopter/plcbc.yaml (which has it).
train:
  safety_filter: false
  filter_box: false
