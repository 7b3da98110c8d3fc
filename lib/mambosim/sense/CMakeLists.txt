mambosim_add_library(sense SOURCES sensors.cpp estimator.cpp truth.cpp DEPS mambosim::model)
