# traffic, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the MPC by the KL term.
off_policy:
  kl_lambda: 5.0
  kl_reference: initial
  noise_std: 0.05
# Session 4, tried and not taken (plcbc train --env traffic --algo plcbc --episodes 300 --seed S
# --config X, X = this file plus the change; final training return = mean of the last 30
# episodes; MPC -31,062):
#   this file, seed 0:                          eval -29,741 at 50, -30,692 at 290; final -30,736
#   off_policy.clip_gradient inward, seed 0:    eval -29,741 at 50, -31,190 at 290; final -30,933
#   actor_lr 2e-4, noise_std 0.05, seed 0 / 1:  final -29,862 / -31,090 (seed 0 best at 200:
#                                               -28,457; seed 1 never leaves the MPC's level)
# The evaluation peaks early (episode 50) and drifts back towards the MPC: the seeds disagree too
# much to choose on 2 runs.
# Session 5 (same command, seeds 0-4, 300 episodes; final = mean of the last 30 training
# returns; MPC final -31,062 ± 12, last evaluation -31,055):
#   session-4 file (noise 0.1):        final -30,737 ± 426,   last eval -30,811 ± 598
#   noise_std 0.05 (chosen):           final -30,036 ± 1,374, last eval -28,803 ± 2,865
#                                      (per seed final -31,228 / -29,022 / -30,835 / -28,730 / -30,363)
#   noise 0.05, kl_lambda 3:           final -30,399 ± 725,   last eval -31,501 ± 1,859
#   kl_reference previous, lambda 1:   final -36,366 ± 6,679 (3 seeds): the evaluation reaches
#                                      -24,300 by episode 70, then collapses (no anchor to the MPC)
# Less exploration noise is what helps: the training return is measured with the noise on, and
# the policy's evaluation improves as well. No setting separates the final return from the MPC's.
# Session 6 (same command; seeds 0-4 unless noted; final / last evaluation; MPC final -31,062 ± 12
# on seeds 0-4, -31,069 ± 12 on seeds 5-9, last evaluation -31,055):
#   session-5 file (lambda 10):        final -30,036 ± 1,374, last eval -28,803 ± 2,865
#     the same, seeds 5-9:             final -30,747 ± 616,   last eval -30,732 ± 477
#   kl_lambda 5 (chosen):              final -29,926 ± 865,   last eval -29,858 ± 892
#     the same, seeds 5-9 (a check on seeds not used to choose):
#                                      final -30,334 ± 924,   last eval -29,861 ± 1,504
#     all 10 seeds:                    final -30,130 ± 510,   last eval -29,859 ± 672
#                                      (lambda 10, 10 seeds: final -30,390 ± 637)
#   kl_lambda 5, noise 0.03:           final -30,488 ± 242,   last eval -29,986 ± 1,619
#   noise 0.03:                        final -30,368 ± 736,   last eval -30,428 ± 680
#   noise 0.02:                        final -30,105 ± 959,   last eval -30,327 ± 961
#   residual 64 (residual_lr 3e-4):    final -30,263 ± 1,034, last eval -30,370 ± 1,308
# lambda 5 is ahead of lambda 10 on both seed sets. Its final return is separated from the MPC's
# on seeds 0-4 and on all 10 seeds, not on seeds 5-9 alone (one seed, 9, ends at the MPC's level).
# Session 10 (the quadcopter gained from a weaker KL weight, docs/rl.md): lambda 0.5 (seeds 0
# and 1, plcbc train --env traffic --algo plcbc --episodes 300 --seed S --config F): final
# -30,336 / -30,233, last evaluations -30,764 / -38,271, the evaluations swinging between
# -25,500 and -48,300 along the way. No better than lambda 5 and far less steady; not taken.
