# log: flight logs (docs/design.md §13): MAT v5 (libmatio, privately) and CSV files read through a
# mapping file into channels, the estimator replay, start-up calibration and vibration statistics,
# plant prediction and fitting. File formats stay here and in io; the physics it replays is sense's
# and model's.
mambosim_add_library(log SOURCES signals.cpp mat5_walker.cpp flight_log.cpp replay.cpp vibration.cpp predict.cpp closed_loop.cpp
  DEPS mambosim::io mambosim::sense mambosim::model mambosim::trajectory
  PRIVATE_DEPS ${MAMBOSIM_MATIO_LIBS} ${MAMBOSIM_NLOPT_LIBS} ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json)
if(MAMBOSIM_MATIO_INCLUDE_DIRS)
  target_include_directories(mambosim_log PRIVATE ${MAMBOSIM_MATIO_INCLUDE_DIRS})
endif()
if(MAMBOSIM_NLOPT_INCLUDE_DIRS)
  target_include_directories(mambosim_log PRIVATE ${MAMBOSIM_NLOPT_INCLUDE_DIRS})
endif()
