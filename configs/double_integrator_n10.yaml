# Double integrator (the classic explicit-MPC benchmark; Bemporad et al. 2002, Automatica 38(1)).
name: double_integrator_n10
A: [[1, 1], [0, 1]]
B: [[1], [0.5]]
Q: [1, 1]
R: 1
horizon: 10
terminal: none
x_min: [-5, -5]
x_max: [5, 5]
u_min: [-1]
u_max: [1]
