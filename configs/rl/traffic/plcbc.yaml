# traffic, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the MPC by the KL term.
off_policy:
  kl_lambda: 10.0
  kl_reference: initial
# Session 4, tried and not taken (plcbc train --env traffic --algo plcbc --episodes 300 --seed S
# --config X, X = this file plus the change; final training return = mean of the last 30
# episodes; MPC -31,062):
#   this file, seed 0:                          eval -29,741 at 50, -30,692 at 290; final -30,736
#   off_policy.clip_gradient inward, seed 0:    eval -29,741 at 50, -31,190 at 290; final -30,933
#   actor_lr 2e-4, noise_std 0.05, seed 0 / 1:  final -29,862 / -31,090 (seed 0 best at 200:
#                                               -28,457; seed 1 never leaves the MPC's level)
# The evaluation peaks early (episode 50) and drifts back towards the MPC: the seeds disagree too
# much to choose on 2 runs.
