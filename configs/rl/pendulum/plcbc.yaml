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
#
# Session 3 (the off-policy core split; eval at episodes 10 / 20 / 30, violations per run; 3 seeds
# unless noted, commands: plcbc train --env pendulum --algo plcbc --episodes E --seed S
# --config X, X = this file plus the one change):
#   critic on the observation (cos, sin, thdot), as DDPG's, 2 seeds: -1036 / -238 / -143, then
#     collapses to -1526 +- 181 at 50 and -1586 at 100 (spinning: 4,656 violations by 140)
#   critic on the MPC parameter (chosen), 2 seeds: -168 / -136 / -121, -120 at 40, 24 violations
#     by 40; the same with the safety filter: -229 / -150 / -121, -135 at 80, 83 +- 66 by 120
#   + residual h 64x64 (lr 1e-3), observation critic: -1020 / -283 / -735, -1308 at 50
#   + residual h 64x64 (lr 1e-3), MPC-parameter critic: -210 / -715 / -474, -314 at 40
# So the critic keeps the MPC parameter here (the wrapped angle costs nothing: the critic sees the
# same state as the actor, and with the observation the per-region affine actor diverged), and the
# residual is off (it destabilises the learnt swing-up at lr 1e-3).
#
# Session 4: the safety filter is on. The 2-seed ablation of session 3 (plcbc reproduce
# pendulum-ablation --seeds 2) measured, without / with it: last evaluation -134.5 +- 189.8 /
# -119.9 +- 5.3, episodes to threshold 42.0 / 41.5, violations 289.5 / 213.0 (README).
# Tried and not taken (seed 0 and 1, 200 episodes, plcbc train ... --config X):
#   (without the filter, seeds 0 / 1: 238 / 341 violations)
#   train.violation_cost 10: 239 / 269 violations (PLCBC's violations come from its swing-up:
#     the evaluation policy itself reaches |thetadot| = 8 about 1.4 times an episode, and the
#     price did not stop it)
#   off_policy.clip_gradient inward: 179 / 321 violations; seed 1 collapsed to -687 at
#     episode 100 and recovered to -122
#   70 % of the violations of seed 0 start outside the MPC's feasible set (violations_infeasible)
# Session 5, less exploration noise (seeds 0-4, 200 episodes, law out/pendulum5/laws; eval after
# 10 / 20, last, violations per run; this file: -209 +- 98 / -139 +- 45, -128.7 +- 24.5, 215 +- 66):
#   noise_std 0.05: -256 +- 210 / -133 +- 31, -119.9 +- 0.7, 244 +- 48
#   noise_std 0.02: -182 +- 2 / -161 +- 106, -121.4 +- 1.5, 218 +- 43
# Both end higher and tighter, but neither lowers the violations (they come from the policy's
# own swing-up, not from the noise) nor separates the early evaluations; not taken.
off_policy:
  gamma: 0.98
  kl_lambda: 1.0
  kl_reference: previous
  critic_input: mpc_parameter
  residual_hidden: 64        # session 8, below
  residual_base: applied
  residual_start: 3000       # session 9, at the end (session 8: 10000)
  clip_gradient: inward      # session 9, at the end
train:
  safety_filter: true
  violation_cost: 50         # session 9, at the end (session 8: 30)
# Session 6 (seeds 0-4, 200 episodes, law out/pendulum5/laws; final training return, eval
# after 10 / 20, last eval, violations per run, training episodes after 20 that hang at the
# bottom all episode (return < -1,500); this file: -230 +- 155, -209 +- 98 / -139 +- 45,
# -128.7 +- 24.5, 215 +- 66, 14.4 +- 9.0; DDPG: -140 +- 18, ..., 102 +- 40, 0.4 +- 1.1):
#   no filter:                  -198 +- 53, -204 +- 83 / -133 +- 19, -145.0 +- 52.1, 267 +- 78, 1.6 +- 4.4
#   filter_outside least_violation (variants/plcbc-least-violation.yaml):
#                               -631 +- 278, -433 +- 191 / -253 +- 52, -544 +- 456, 47 +- 130
#                               (0 in four seeds), 46 +- 52: safe, but the swing-up is blocked
#   residual 64, residual_lr 1e-4: -167 +- 54, -209 +- 62 / -786 +- 782, -136 +- 42, 645 +- 746
#                               (two seeds spin after the swing-up), 14 +- 13
#   critic_input both (2 seeds): 368 / 446 violations by the end, final -368 / -446
# The hanging episodes come with the filter: its linear model (15 th for 15 sin th) is wrong near
# the bottom, and its projections there undo the pumping in some episodes (without the filter
# four seeds of five have none). Without the filter, violations rise instead. No setting tried
# gives both; the filter stays (the lower violations and the better last evaluation).
# Session 7, the residual around the applied action (off_policy.residual_base: applied, h 64x64,
# seeds 0-4, 200 episodes, law from plcbc solve configs/pendulum_n3.yaml; eval after 10 / 20,
# last eval, violations per run, the last policy's violations per eval episode; this file
# reproduced bit for bit: -209 +- 98 / -139 +- 45, -128.7 +- 24.5, 215 +- 66, 1.0 +- 0.2):
#   applied, lr 1e-3:               -224 +- 76 / -775 +- 536, -149.2 +- 71.3, 408 +- 272, 0.5 +- 1.2
#   applied, lr 3e-4:               -214 +- 94 / -793 +- 624, -143.1 +- 40.9, 562 +- 485, 0.4 +- 0.3
#   applied, lr 1e-4:               -208 +- 79 / -751 +- 711, -138.2 +- 32.1, 458 +- 356, 0.2 +- 0.3
#   applied, h frozen 4,000 updates: -388 +- 423 / -431 +- 472, -127.9 +- 12.6, 355 +- 314, 0.3 +- 0.6
#   applied, h frozen 10,000:       -388 +- 423 / -431 +- 472, -126.8 +- 14.0, 717 +- 1421, 0.0 +- 0.0
#   the same without the filter     -372 +- 433 / -436 +- 477, -121.0 +- 2.5, 341 +- 253, 0.3 +- 0.3
#   (then variants/plcbc-residual-applied.yaml, removed in session 8):
# (h's initialisation draws from the seed's stream, so every residual run differs from the
# base from the first episode, which is why the two frozen-h rows already differ at 10.)
# The applied residual does what it was built for: the last policies stop overshooting (eval
# violations 1.0 -> 0.0-0.5 per episode; with affine h, h gets no gradient where the law
# saturates, OffPolicyUpdate.AppliedResidualLearnsWhereTheAffineLawSaturates). But while it
# learns, some seeds spin for tens of episodes (15-40 violations per eval episode between
# episodes 15 and 50), at every step size tried, so the violations during training rise.
# Not taken.
# Session 8: the applied residual AND a price on violations (train.violation_cost), taken.
# Seeds 0-4 (2 where noted), 200 episodes, law out/pendulum/laws/pendulum.bin; eval after
# 10 / 20, last eval, violations per run, the last policy's violations per eval episode, training
# episodes after 20 that hang at the bottom; the session-7 form of this file (no residual, no
# price): -254 +- 137 / -122.4 +- 0.6, -120.8 +- 1.3, 258 +- 80, 0.9 +- 0.4, 12.6 +- 8.2:
#   applied, start 10000, price 30 (chosen): -333 +- 351 / -207 +- 234, -121.1 +- 0.9,
#                                  125 +- 60 (87 / 87 / 204 / 110 / 136), 0.0, 6.8 +- 7.0
#   the same, start 0:             -256 +- 170 / -506 +- 649, -123.3 +- 2.1,
#                                  134 +- 169 (52 / 48 / 17 / 223 / 329), 0.0, 2.8 +- 3.0
#                                  (seeds 3 and 4 spin in their first 20 episodes while h learns
#                                  from an untrained critic)
#   start 0, residual_lr 3e-4:     253 / 371 / 396 / 213 violations (seeds 0, 1, 3, 4): worse
#   start 0, residual_lr 3e-3 (seeds 3, 4): 421 / 267
#   start 3000 (seeds 0, 1):       89 / 105;   price 10, start 10000 (seeds 0, 1): 100 / 161
#   price 100, start 0 (seeds 0, 1): 91 / 81, one last eval collapses (-261.8 +- 1764)
#   no residual, price 10 and clip_gradient inward (seeds 0, 1): 228 / 170
# What the price does: the last policies no longer touch |thetadot| = 8 (0.0 per eval episode,
# from 0.9), because h, acting on the applied action, can brake where every region's affine law
# is saturated; without h the price has nothing to move (the session-4 price 10 alone: 239 /
# 269). What it does not: the violations of episodes 20-80, before h acts and while it starts,
# so the total stays above DDPG's 102 +- 40 (not separated).
# DDPG with the same price (variants/ddpg-violation-cost.yaml, seeds 0-4): 33.8 +- 20.6
# violations (52 / 50 / 22 / 15 / 30), last eval -127.6 +- 3.9: with the price for both, DDPG is
# the safer learner (README).
# Seeds 5-9 (out of sample, the same commands): this file 104.0 +- 114.3 violations (53 / 51 /
# 50 / 264 / 102), last eval -123.7 +- 3.3, 0.0 per eval episode; session 7's form 219.4 +- 97.7,
# -133.7 +- 37.1, 0.9 +- 0.5; DDPG 143.4 +- 88.2, -124.5 +- 2.6, 0.0.
# The same without the filter (variants/plcbc-no-filter.yaml): 87 / 52 (seeds 0, 1; the
# ablation), 301 (seed 2, stopped at 164 episodes: more than with the filter), 57 (seed 3, at
# 170): the filter stays.
# Session 9 (seeds 0-4, 200 episodes, law out/pendulum/laws/pendulum.bin; eval after 10 / 20,
# last eval, violations per run, the last policy's violations per eval episode; the session-8
# form of this file: -333 +- 351 / -207 +- 234, -121.1 +- 0.9, 125 +- 60, 0.0). Its violations
# come from episodes 10-60: the affine laws' swing-up overshoots (the noise-free policy reaches
# |thetadot| = 8 about once an episode between episodes 30 and 50) and, when h starts, a few
# episodes spin. Each row changes the session-8 form as stated:
#   clip_gradient inward:               -187 +- 61 / -150 +- 75, -120.9 +- 0.5, 109 +- 76, 0.2
#   inward, h start 0:                  -197 +- 48 / -813 +- 509, -134.8 +- 30.2, 283 +- 218
#                                       (four seeds spin in episodes 10-30, then none)
#   inward, h start 2000:               violations 93 +- 28
#   inward, h start 3000:               -187 +- 61 / -184 +- 135, -129.7 +- 20.5, 62 +- 42
#   inward, h start 5000:               violations 75 +- 53
#   inward, start 3000, price 50 (chosen): -187 +- 61 / -174 +- 141, -122.9 +- 1.2,
#                                       43 +- 17 (62 / 34 / 32 / 34 / 53), 0.0; none after
#                                       episode 70 in any seed
#   inward, start 3000, price 100:      violations 56 +- 27, last -124.2 +- 1.8
#   inward, start 5000, price 50:       violations 78 +- 50
#   inward, start 3000, kl_lambda 3:    violations 414 +- 350 (the affine laws learn slower and
#                                       h spins longer)
#   inward, start 3000, noise_std 0.05: violations 114 +- 88
#   TD3's core for PLCBC (two critics, policy delay 2, target smoothing; h start 5000 actor
#     updates, the same episode): -798 +- 173 / -215 +- 142, -126.3 +- 14.5, 122 +- 79
#   a bounded h (h = b tanh(MLP), b = 0.25 or 0.5 of the half range; inward, start 0 or 10000):
#     134-169 violations per run: the bound also limits the braking h learns; not kept
# Seeds 5-9 (out of sample, the same commands) for the chosen form: violations 75 +- 80 (8 / 37 /
# 97 / 175 / 60), last eval -127.4 +- 13.9, after 20 episodes -122.5 +- 1.1; the session-8 form
# there: 104 +- 114; DDPG: 143 +- 88.
# The screening above ran partly on the build before acting with h moved to Eigen (float
# round-off; the runs are chaotic in it). The study's own runs with this file (plcbc reproduce
# pendulum --seeds 5 --out out/pendulum, README): -187 +- 61 / -174 +- 141, -122.4 +- 1.0,
# 46.4 +- 9.9 violations (54 / 48 / 35 / 42 / 53), 0.0 per eval episode. Seeds 2-4 of two
# ablation variants (plcbc train ... --variant V, with the ablation's seeds 0 and 1):
# plcbc-plain-clip 183.6 +- 262.1 (72 / 11 / 42 / 284 / 509), plcbc-no-filter 79.8 +- 84.2
# (48 / 49 / 64 / 38 / 200).
