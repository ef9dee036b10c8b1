# PLCBC without the residual h (rl/residual.h) on top of configs/rl/quadcopter/plcbc.yaml: the
# per-region affine policies alone.
off_policy:
  residual_hidden: 0
