# io: file formats (the YAML archive, yaml.h, is the only user of yaml-cpp, privately; file_archive.h
# reads and documents one YAML file through the schema's Archive), atomic and durable files, number formatting, the time series' file formats (a table of named double
# columns). No simulation: the engine (sim) says what the columns are, and the scenario module
# composes io with the engine.
mambosim_add_library(io SOURCES atomic_file.cpp console.cpp dir_lock.cpp io_error.cpp number_format.cpp posix_file.cpp text_file.cpp timeseries.cpp yaml.cpp file_archive.cpp DEPS mambosim::math mambosim::schema PRIVATE_DEPS ${MAMBOSIM_YAML_CPP_LIBS} ${MAMBOSIM_FMT_LIBS})
