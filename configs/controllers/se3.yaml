# Geometric tracking control on SE(3) (Lee, Leok & McClamroch, CDC 2010), docs/design.md §5.3.
# Gains by the rule k_x = m ω², k_v = 2 ζ ω m (position, per axis of I) and k_R = J ω²,
# k_Ω = 2 ζ ω J (attitude, per axis of B), from the controller's model of the Mambo.
type: se3
params:
  position_frequency_xy: 2.5    # rad/s, north/east
  position_frequency_z: 2.5     # rad/s, down
  position_damping: 0.9
  attitude_frequency_rp: 20.0   # rad/s, roll/pitch (8× the position loop)
  attitude_frequency_yaw: 8.0   # rad/s, yaw (small yaw authority: rotors saturate beyond ~13° at 8 rad/s)
  attitude_damping: 0.8
