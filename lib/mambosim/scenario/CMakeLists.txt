# scenario: the composition root. The schema of scenario, vehicle, controller and estimator files
# (config.cpp, read through io's YAML archive), the built objects, and a run with its outputs
# (output.cpp): file → config → built objects → engine (sim) → outputs (io).
mambosim_add_library(scenario SOURCES config.cpp output.cpp DEPS mambosim::metrics mambosim::sim mambosim::io PRIVATE_DEPS ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json)
