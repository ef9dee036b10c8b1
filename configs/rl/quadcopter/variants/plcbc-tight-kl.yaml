# PLCBC on top of configs/rl/quadcopter/plcbc.yaml with the KL weight of sessions 4-9
# (kl_lambda 10): the policy stays within a few units of the MPC's evaluation.
off_policy:
  kl_lambda: 10.0
