mambosim_add_library(sense SOURCES sensors.cpp estimator.cpp truth.cpp DEPS mambosim::model mambosim::schema
  PRIVATE_DEPS ${MAMBOSIM_FMT_LIBS})
