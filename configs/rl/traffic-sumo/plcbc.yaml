# traffic-sumo, PLCBC-DDPG: the overrides of configs/rl/traffic/plcbc.yaml (measured on the
# store-and-forward env traffic, docs/tuning.md), not tuned on SUMO.
off_policy:
  kl_lambda: 5.0             # KL weight, as traffic
  noise_std: 0.05            # exploration, of the half input range, as traffic
