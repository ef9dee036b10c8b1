# DDPG learning from the reward priced for violations as PLCBC's (train.violation_cost 50 in
# configs/rl/pendulum/plcbc.yaml), on top of configs/rl/pendulum/ddpg.yaml: whether the price
# alone makes a learner from scratch as safe.
# Measured (plcbc train --env pendulum --algo ddpg --episodes 200 --seed S --variant
# ddpg-violation-cost, seeds 0-4): price 30 (session 8): 33.8 +- 20.6 violations per run, last
# eval -127.6 +- 3.9; price 50 (session 9): 27.0 +- 22.5 (7 / 50 / 34 / 10 / 34), -125.5 +- 3.1.
train:
  violation_cost: 50
