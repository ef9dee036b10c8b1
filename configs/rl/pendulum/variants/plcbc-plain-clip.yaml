# PLCBC whose actor loss differentiates through the plain clip (off_policy.clip_gradient zero: no
# gradient where the action is saturated) instead of the inward one, on top of
# configs/rl/pendulum/plcbc.yaml. Outside the MPC's domain most regions' affine laws saturate, and
# with the plain clip the price on violations cannot brake them there.
off_policy:
  clip_gradient: zero
