mambosim_add_library(control
  SOURCES pid.cpp flatness.cpp
  DEPS mambosim::model mambosim::trajectory PRIVATE_DEPS fmt::fmt)
