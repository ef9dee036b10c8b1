# MPC problem of env 'pendulum', written by: plcbc rollout --env pendulum --write-problem (see docs/envs.md)
name: pendulum_n3
A:
  - [1.0375000000000001, 0.050000000000000003]
  - [0.75, 1]
B:
  - [0.0075000000000000015]
  - [0.15000000000000002]
Q: [1, 0.10000000000000001]
R: [0.001]
horizon: 3
terminal: lqr
x_min: [-.inf, -8]
x_max: [.inf, 8]
u_min: [-2]
u_max: [2]
parameter_box:
  min: [-3.1415926535897931, -8]
  max: [3.1415926535897931, 8]
