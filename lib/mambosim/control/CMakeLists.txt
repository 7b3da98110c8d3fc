mambosim_add_library(control
  SOURCES pid.cpp command.cpp flatness.cpp care.cpp error_state.cpp attitude.cpp tgelqr.cpp registry.cpp
    geometric.cpp se3.cpp mellinger.cpp indi.cpp baselines.cpp plugin_loader.cpp step_timeout.cpp
  DEPS mambosim::model mambosim::trajectory mambosim::schema PRIVATE_DEPS ${MAMBOSIM_FMT_LIBS} ${CMAKE_DL_LIBS})
