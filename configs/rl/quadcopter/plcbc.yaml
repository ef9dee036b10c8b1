# quadcopter, PLCBC-DDPG: overrides of the defaults (docs/rl.md, "Hyperparameters"). Every
# value was chosen by measurement; the alternatives are tabled in docs/tuning.md.
off_policy:
  noise_std: 0.02            # exploration, of the half input range; 0.05 leaves the law's domain
  kl_sigma: 0.02             # KL's Gaussian std, as the noise; the weight is kl_lambda / (2 * 0.02^2)
  kl_lambda: 0.1             # 1 and above hold the policy at the MPC, 0.03 dips deeper, 0 collapses
  residual_hidden: 64        # h, 64x64: a little better on average (within the seeds' spread)
  residual_base: applied     # h corrects the clipped action
  residual_start: 3000       # h frozen for 3,000 actor updates while the critic learns
train:
  safety_filter: true        # MPC safety filter on every applied action
  filter_box: true           # the filter also keeps the states in the law's box (no crash)
