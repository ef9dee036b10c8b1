# PLCBC learning from the env's reward alone (train.violation_cost 0) on top of
# configs/rl/pendulum/plcbc.yaml, which prices each step at |thetadot| = 8.
train:
  violation_cost: 0
