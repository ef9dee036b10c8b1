# PLCBC with the residual h added to the unclipped affine law (off_policy.residual_base affine:
# the paper's remark as written) instead of to the applied action, on top of
# configs/rl/pendulum/plcbc.yaml. Outside the MPC's domain that law saturates, and there h gets
# no gradient (OffPolicyUpdate.AppliedResidualLearnsWhereTheAffineLawSaturates).
off_policy:
  residual_base: affine
