mambosim_add_library(io SOURCES config.cpp output.cpp DEPS mambosim::sim PRIVATE_DEPS yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
