# PLCBC with the residual h around the applied action, frozen for its first 10,000 actor updates,
# without the filter (session 7, configs/rl/pendulum/plcbc.yaml): the best last evaluation
# measured (-121.0 +- 2.5, 5 seeds), but 341 +- 253 violations while learning.
off_policy:
  residual_hidden: 64
  residual_base: applied
  residual_start: 10000
train:
  safety_filter: false
