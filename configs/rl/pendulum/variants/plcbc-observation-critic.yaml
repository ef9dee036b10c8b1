# PLCBC whose critic sees the observation (cos, sin, thetadot), as DDPG's does, instead of the MPC
# parameter (configs/rl/pendulum/plcbc.yaml).
off_policy:
  critic_input: observation
