# tune: parameters chosen by an NLopt optimiser over the statistics of sweeps (lib/mambosim/sweep runs every
# evaluation). Tune files are read through the study files' archive (mambosim/io/file_archive.h, io's FileReader);
# reference.cpp generates docs/sweeps.md's key tables from the sweep, tune and baseline visit
# functions. NLopt and the JSON library stay private.
mambosim_add_library(tune SOURCES tune.cpp reference.cpp
  DEPS mambosim::sweep
  PRIVATE_DEPS ${MAMBOSIM_NLOPT_LIBS} ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json)
if(MAMBOSIM_NLOPT_INCLUDE_DIRS)
  target_include_directories(mambosim_tune PRIVATE ${MAMBOSIM_NLOPT_INCLUDE_DIRS})
endif()
