mambosim_add_library(integrate SOURCES cvode_integrator.cpp fast_nvector.cpp
  DEPS mambosim::model
  PRIVATE_DEPS SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
               SUNDIALS::sunmatrixdense_shared SUNDIALS::sunnonlinsolfixedpoint_shared SUNDIALS::sunnonlinsolnewton_shared)
