# quadcopter, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the MPC by the KL term.
# Exploration 0.02 of the half input range: with the default 0.1 (and already 0.05) the
# noise-perturbed MPC leaves its domain and the quadcopter diverges within an episode
# (measured on the explicit law: 0.01 / 0.02 keep every state of 2 episodes inside the domain,
# return ~ -580 as without noise; 0.05 leaves it at 40 % of the steps).
# kl_sigma 0.02 keeps the KL term's weight as tuned (it followed the exploration noise before).
#
# Session 4: the safety filter is on and keeps the predicted states in the law's box
# (train.filter_box), and a region's first actor steps are warmed up (region_lr_warmup 100).
# Measured, seed 1, 300 episodes (plcbc train --env quadcopter --algo plcbc --episodes 300
# --seed 1 --law quad.bin --config X), last evaluations (MPC -542.0), crashes in training:
#   filter:                        -533 .. -548 over the last 100 episodes, 5 crashes
#   filter + warm-up 100:          -525 .. -535, 13 crashes
#   filter + box + warm-up 100:    -541.6 .. -542.1, 0 crashes, 0 violations, mean training
#                                  return -551.5 (chosen: the MPC's safety and level, kept)
#   filter + box + lambda 1, previous:  diverges (-11,800 at 40, 16 crashes by 50)
#   filter, exploration 0.05:      32 crashes in 45 episodes
# The crashes are position losses (5 m off, ~20 steps after a waypoint switch): the MPC has no
# position constraint, so the filter without the box cannot prevent them.
# Session 7 (seeds 0-4, 300 episodes, law from plcbc solve configs/quadcopter_n3.yaml; last eval,
# crashes; this file in session 4: -541.9 +- 0.2, 0; MPC -542.0): kl_lambda 5: -542.1 +- 0.3, 0
# crashes, no gain. The KL weight is not what holds the nominal gain back; the box filter is (the
# filter without the box reached -525 .. -535 with crashes, above).
# Session 8: the filter's box doubled (train.filter_box_scale 2; seeds 0 and 1, stopped after
# 150 episodes, law from plcbc solve configs/quadcopter_n3.yaml): the filter never intervened
# (0 interventions, 0 violations, 0 crashes) and the evaluations stayed at -541.4 .. -542.9, as
# with the law's own box. So neither the box nor the KL weight (session 7) is what holds the gain
# back. The per-region policies learn from few samples each: 60,000 training steps over 69,776
# regions. Not taken (the key stays for such measurements).
# Session 8, the shared residual h around the applied action (off_policy.residual_hidden 64,
# residual_base applied; seeds 0 and 1, law as above): with this file's lambda 10 the last
# evaluations are -542.2 / -542.2 (0 violations; h is held at zero by the KL term like the
# regions); with kl_lambda 1 (stopped at 160 episodes) they wander between -539 and -556 and
# stand at -545.6 / -544.9, below the MPC. Not taken.
# Session 9: h around the applied action with the regions held less (kl_lambda 3), h from actor
# update 3,000 at residual_lr 3e-4 (seed 0, 300 episodes, law as above): the evaluations fall to
# -545 in the first 30 episodes and stay below the MPC (-542.1 .. -543.8; last -543.0), no
# violation. Not taken.
#
# Session 10: the KL weight was what held the policy at the MPC after all. With kl_sigma 0.02 the
# term is lambda * |mu - mu_old|^2 / (2 * 0.02^2) in units of the half input range, a weight of
# 12,500 per squared half range at lambda 10: every lambda tried before (10, 5, 3, 1) kept the
# evaluations within a few units of the MPC's -542.
# Room there is: the implicit MPC with N = 10 and the law's box as state bounds evaluates at
# -301.6 (N = 10 without the box: -276.7; N = 3 is the MPC here). Measured (seeds 0 and 1, 300
# episodes, plcbc train --env quadcopter --algo plcbc --episodes 300 --seed S --law quad.bin
# --config F; h around the applied action from actor update 3,000, no per-region warm-up, filter
# with the box; eval after 10 / last; worst training episode; crashes):
#   kl_lambda 0.3:                 -571 / -530.0, -535.3; 0 crashes
#   kl_lambda 0.1 (this file):     -647, -626 / -477.7, -493.6; worst -743, -679; 0 crashes
#   kl_lambda 0.03:                -928, -605 / -466.6, -377.2; worst -2,267, -1,751; 0 crashes
#   kl_lambda 0 (100 episodes):    collapses, -19,380 at 90, 96 crashes
#   0.1 without h:                 -647, -626 / about -500 .. -530 at 190 (stopped)
#   0.1 with warm-up 100:          -643, -624 / about -500 at 90 (stopped); the warm-up is not
#                                  what matters, so it is off
#   0.1 with exploration 0.05:     -583, -555 / -501, -473
#   0.03, regions and h both from update 3,000 (off_policy.region_start, a critic warm-up):
#                                  collapses at episode 20 (197 crashes); not taken
#   0.1 with the KL weight scheduled from 10 (off_policy.kl_lambda_start 10, kl_decay_updates
#   6,000; seed 0, 100 episodes): the dip comes later, not smaller (-750 at 30, worst -807);
#   from 1 over 4,000: -804 at 20, worst -885. Not taken.
#   0.1 with actor_lr and residual_lr 3e-4 (seeds 0-4): last evaluations -461.9 / -457.4 /
#   -496.7 / -486.8 / -517.9 (mean -484.1; this file's -477.9 +- 13.2), worst training episodes
#   -653 .. -716 (this file's -674 .. -743), 0 crashes. No better; not taken.
# 0.1 is taken over 0.03: less gain, but its worst training episode is -743 instead of -2,267
# and it is further from the collapse at 0. Its cost is a dip while the policy first moves: the
# training returns are below the MPC's for about 25 episodes (README).
off_policy:
  noise_std: 0.02
  kl_sigma: 0.02
  kl_lambda: 0.1
  kl_reference: initial
  region_lr_warmup: 0
  residual_hidden: 64
  residual_base: applied
  residual_start: 3000
train:
  safety_filter: true
  filter_box: true
