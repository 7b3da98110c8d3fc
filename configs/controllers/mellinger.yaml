# Mellinger & Kumar (ICRA 2011): geometric control with the differential-flatness feed-forward of
# the body rates (the reference jerk), docs/design.md §5.3. The same gain rule as se3.yaml:
# k_x = m ω², k_v = 2 ζ ω m, k_R = J ω², k_Ω = 2 ζ ω J, from the controller's model of the Mambo.
type: mellinger
params:
  position_frequency_xy: 2.5    # rad/s, north/east
  position_frequency_z: 2.5     # rad/s, down
  position_damping: 0.9
  attitude_frequency_rp: 20.0   # rad/s, roll/pitch (8× the position loop)
  attitude_frequency_yaw: 8.0   # rad/s, yaw (small yaw authority: rotors saturate beyond ~13° at 8 rad/s)
  attitude_damping: 0.8
