mambosim_add_library(integrate SOURCES cvode_integrator.cpp fast_nvector.cpp
  DEPS mambosim::model
  PRIVATE_DEPS ${MAMBOSIM_SUNDIALS_LIBS})
