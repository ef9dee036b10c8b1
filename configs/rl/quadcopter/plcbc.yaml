# quadcopter, PLCBC-DDPG: the MPC clone fine-tuned per region, held near the MPC by the KL term.
# Exploration 0.02 of the half input range: with the default 0.1 (and already 0.05) the
# noise-perturbed MPC leaves its domain and the quadcopter diverges within an episode
# (measured on the explicit law: 0.01 / 0.02 keep every state of 2 episodes inside the domain,
# return ~ -580 as without noise; 0.05 leaves it at 40 % of the steps).
# kl_sigma 0.02 keeps the KL term's weight as tuned (it followed the exploration noise before).
off_policy:
  noise_std: 0.02
  kl_sigma: 0.02
  kl_lambda: 10.0
  kl_reference: initial
