mambosim_add_library(model SOURCES vehicle.cpp mixer.cpp DEPS mambosim::math)
