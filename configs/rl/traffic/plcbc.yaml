# traffic, PLCBC-DDPG: overrides of the defaults (docs/rl.md, "Hyperparameters"). Every value
# was chosen by measurement; the alternatives are tabled in docs/tuning.md.
off_policy:
  kl_lambda: 5.0             # KL weight; ahead of 10 and 3 on seeds 0-4 and 5-9, 0.5 unsteady
  noise_std: 0.05            # exploration, of the half input range; 0.1 gains less
