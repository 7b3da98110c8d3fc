mambosim_add_library(schema SOURCES archive.cpp DEPS mambosim::math)
