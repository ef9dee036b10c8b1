# DDPG learning from the reward priced for violations as PLCBC's (train.violation_cost 30 in
# configs/rl/pendulum/plcbc.yaml), on top of configs/rl/pendulum/ddpg.yaml: whether the price
# alone makes a learner from scratch as safe.
train:
  violation_cost: 30
