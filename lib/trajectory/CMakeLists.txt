mambosim_add_library(trajectory
  SOURCES reference.cpp min_snap.cpp
  DEPS mambosim::math)
