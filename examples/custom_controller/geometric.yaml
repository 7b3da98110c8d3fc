# A controller file for the example's registered controller (main.cpp registers `geometric`).
type: geometric
params:
  position_omega: 2.0   # rad/s
  position_zeta: 0.9
  attitude_omega: 20.0  # rad/s
  attitude_zeta: 0.8
