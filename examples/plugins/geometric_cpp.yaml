# The geometric controller as a C++ plugin (geometric.cpp, the class in geometric_scalar.h), built
# by this folder's CMakeLists.txt into build/ (the library path is relative to this file):
#   mambosim run scenarios/paper_lemniscate.yaml --controller examples/plugins/geometric_cpp.yaml
type: plugin
library: build/libgeometric_cpp.so
name: geometric_cpp
params:
  position_omega: 2.0   # rad/s
  position_zeta: 0.9
  attitude_omega: 20.0  # rad/s
  attitude_zeta: 0.8
  altitude_ki: 0.0      # 1/s³, the altitude integrator: 0 = none (Lee et al.); 4 on hardware_like
