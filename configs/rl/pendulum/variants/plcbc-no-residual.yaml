# PLCBC without the residual h (rl/residual.h) on top of configs/rl/pendulum/plcbc.yaml: the
# per-region affine policies alone, still priced for violations (train.violation_cost).
off_policy:
  residual_hidden: 0
