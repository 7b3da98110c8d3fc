mambosim_add_library(model SOURCES vehicle.cpp mixer.cpp allocator.cpp wind.cpp aerodynamics.cpp ground.cpp loads.cpp DEPS mambosim::math)
