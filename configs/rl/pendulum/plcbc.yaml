# Pendulum-v1, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the previous iterate by
# the KL term (a trust region, as KL(pi_old || pi) reads in the paper).
# Measured (plcbc train --env pendulum --algo plcbc --episodes 80 --seed 0 --config X), eval
# return at episodes 10 / 20 / 30 / last:
#   lambda 10, initial (the MPC clone):  stays at the MPC's -992 (the linear MPC cannot swing up)
#   lambda 1,  initial:                  worse than the MPC (-1230 at the end)
#   lambda 0.1, initial:                 -127 / -155 / -180, then unstable (-383 at the end)
#   lambda 10, previous:                 -717 / -210 / -181 / -125
#   lambda 3,  previous:                 -349 / -127 / -123, dips to -317, -120
#   lambda 1,  previous (chosen):        -182 / -149 / -120 / -119; seeds 1, 2: -155 / -123 / -121
#                                        and -322 / -121 / -120 (DDPG: -1448 / -878 / -124)
off_policy:
  gamma: 0.98
  kl_lambda: 1.0
  kl_reference: previous
