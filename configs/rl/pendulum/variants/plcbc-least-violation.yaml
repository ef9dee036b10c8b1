# PLCBC with the safety filter's least-violation fallback outside the MPC's feasible set
# (train.filter_outside, control/safety_filter.h) on top of configs/rl/pendulum/plcbc.yaml.
# Measured (session 6, plcbc train --env pendulum --algo plcbc --episodes 200 --seed S
# --variant plcbc-least-violation --law out/pendulum5/laws/pendulum.bin, seeds 0-3):
#   0 violations in every run (the recommended form: 215 +- 66 per run), but the swing-up
#   is blocked: final training return -608 / -532 / -1663 / -527, last evaluation
#   -509 / -235 / -1363 / -231 (recommended: -128.7 +- 24.5). Outside the feasible set the
#   linear model (sin th ~ th, 15 th against the real 15 sin th) predicts a violation whenever
#   the pendulum moves fast near the bottom, so the fallback brakes exactly where the swing-up
#   needs speed. Not taken; kept as the safe-but-slow end of the trade-off.
train:
  filter_outside: least_violation
