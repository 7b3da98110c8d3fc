mambosim_add_library(trajectory
  SOURCES reference.cpp
  DEPS mambosim::math)
