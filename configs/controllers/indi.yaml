# INDI attitude control (Smeur, Chu & de Croon, JGCD 2016) under a differential-flatness outer loop
# (as in Tal & Karaman, T-CST 2021), docs/design.md §5.3. The Mambo measures no rotor speed: the
# torque increment starts from the controller's motor model (the first-order lag driven by the
# commanded speeds). Loop gains as se3.yaml's rule (ω², 2ζω per axis as angular accelerations).
type: indi
params:
  position_frequency_xy: 2.5    # rad/s, north/east
  position_frequency_z: 2.5     # rad/s, down
  position_damping: 0.9
  attitude_frequency_rp: 20.0   # rad/s, roll/pitch
  attitude_frequency_yaw: 8.0   # rad/s, yaw
  attitude_damping: 0.8
  filter_frequency: 20.0        # rad/s, second-order low-pass on gyro-derived α and on the torque estimate
                                # (50 rad/s diverges on hardware_like_indoor: the motor model does not know
                                # its one-period actuation delay; docs/design.md §5.3)
  filter_damping: 0.55
