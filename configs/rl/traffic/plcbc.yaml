# traffic, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the MPC by the KL term.
off_policy:
  kl_lambda: 10.0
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
