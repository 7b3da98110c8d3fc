include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(_mambosim_libs GLOBAL PROPERTY MAMBOSIM_LIBRARIES)
install(TARGETS ${_mambosim_libs} EXPORT mambosimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
get_property(_mambosim_bundled GLOBAL PROPERTY MAMBOSIM_BUNDLED_ARCHIVES)
if(_mambosim_bundled)
  install(FILES ${_mambosim_bundled} DESTINATION ${CMAKE_INSTALL_LIBDIR}/mambosim)
endif()
install(TARGETS mambosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY lib/mambosim/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mambosim FILES_MATCHING PATTERN "*.h"
  PATTERN "internal" EXCLUDE)
install(DIRECTORY configs scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/mambosim)
install(EXPORT mambosimTargets NAMESPACE mambosim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mambosim)
configure_package_config_file(cmake/mambosimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mambosimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mambosim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mambosimConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mambosimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mambosimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mambosim)
