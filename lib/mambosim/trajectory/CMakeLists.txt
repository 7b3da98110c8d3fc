mambosim_add_library(trajectory
  SOURCES reference.cpp reference_types.cpp min_snap.cpp takeoff.cpp
  DEPS mambosim::math mambosim::schema)
