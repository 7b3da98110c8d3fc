find_package(GTest REQUIRED)
include(GoogleTest)

mambosim_add_test(test_so3 SOURCES test_so3.cpp DEPS mambosim::math LABELS unit)
mambosim_add_test(test_model SOURCES test_model.cpp DEPS mambosim::model mambosim::io LABELS physics)
