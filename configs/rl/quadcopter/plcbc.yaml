# quadcopter, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the MPC by the KL term.
off_policy:
  kl_lambda: 10.0
  kl_reference: initial
