mambosim_add_library(io SOURCES config.cpp number_format.cpp output.cpp timeseries.cpp DEPS mambosim::sim PRIVATE_DEPS ${MAMBOSIM_YAML_CPP_LIBS} ${MAMBOSIM_FMT_LIBS} nlohmann_json::nlohmann_json)
