mambosim_add_library(metrics SOURCES metrics.cpp metric_table.cpp DEPS mambosim::sim mambosim::integrate PRIVATE_DEPS ${MAMBOSIM_FMT_LIBS})
