find_package(GTest REQUIRED)
include(GoogleTest)

mambosim_add_test(test_so3 SOURCES test_so3.cpp DEPS mambosim::math LABELS unit)
mambosim_add_test(test_model SOURCES test_model.cpp DEPS mambosim::model mambosim::io LABELS physics)
mambosim_add_test(test_engine SOURCES test_engine.cpp DEPS mambosim::io LABELS physics)
mambosim_add_test(test_pid SOURCES test_pid.cpp DEPS mambosim::io LABELS physics)
mambosim_add_test(test_config SOURCES test_config.cpp DEPS mambosim::io LABELS config)
