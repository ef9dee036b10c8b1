# plcbc whose safety filter keeps the MPC's constraints only, not the law's box, on top of
# configs/rl/quadcopter/plcbc.yaml.
train:
  filter_box: false
