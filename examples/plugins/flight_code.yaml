# A whole flight code on the raw sensors (flight_code.c: its own estimator and controller, in the
# shape of Simulink Embedded Coder output; flight_code_plugin.c wraps it), built by this folder's
# CMakeLists.txt into build/ (the library path is relative to this file). It needs a scenario with
# onboard sensors (an estimator section), e.g.:
#   mambosim run scenarios/hardware_like_indoor.yaml --controller examples/plugins/flight_code.yaml
type: plugin
library: build/libflight_code.so
name: flight_code
params:
  position_omega: 1.5   # rad/s
  position_zeta: 0.9
  attitude_omega: 12.0  # rad/s
  attitude_zeta: 0.8
  altitude_omega: 3.0   # rad/s
  altitude_ki: 8.0      # 1/s³, the integrator that learns a heavier plant's or weaker rotors' thrust
