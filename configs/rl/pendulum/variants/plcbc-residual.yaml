# PLCBC with the residual network h (64x64, rl/residual.h) on top of configs/rl/pendulum/plcbc.yaml.
off_policy:
  residual_hidden: 64
