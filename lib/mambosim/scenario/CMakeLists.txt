# scenario: the composition root, one concern per file. The schema of scenario, vehicle,
# controller and estimator files (schema.cpp, its archives internal/archives.h: read through io's
# YAML archive), composition (compose.cpp: files, --controller, --set), validation
# (validate.cpp), building the objects (build.cpp), loading (load.cpp: LoadScenario,
# ScenarioLoader), the configuration reference (documentation.cpp), and a run with its outputs
# (output.cpp): file → config → built objects → engine (sim) → outputs (io).
mambosim_add_library(scenario
  SOURCES schema.cpp compose.cpp validate.cpp build.cpp load.cpp documentation.cpp output.cpp
  DEPS mambosim::metrics mambosim::sim mambosim::io PRIVATE_DEPS ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json)
