# Which builds of the third-party libraries mambosim links.
#
# Static (the default): SUNDIALS from Debian's static archives, yaml-cpp's archive, fmt as headers,
# and the mambosim executable linked statically but for the C library (mambosim_static_executable
# below). A dynamically linked mambosim spends about 4 ms of every run loading nine shared objects
# (measured with `hyperfine 'mambosim --version'`), which is a third of a whole paper-lemniscate
# run; a static one starts in about 1 ms. Sweeps and CI start thousands of processes, so this is
# the default. MAMBOSIM_STATIC_DEPS=OFF links the shared
# libraries instead (for distributions without the archives).
option(MAMBOSIM_STATIC_DEPS "Link SUNDIALS, yaml-cpp, fmt and the C++ runtime statically into the mambosim executable" ON)

include(GNUInstallDirs)

# mambosim_bundled_archive(OUT ARCHIVE ROOT): ARCHIVE as a link item. An archive that the project
# built into the build tree (ROOT, from scripts/build-sundials or scripts/build-nlopt) is installed
# beside mambosim's own (MAMBOSIM_BUNDLED_ARCHIVES, cmake/MambosimInstall.cmake), and the exported
# targets name that installed copy, so an installed package does not point into a build tree that
# may be gone. A system archive (ROOT empty) is named by its path in both.
set_property(GLOBAL PROPERTY MAMBOSIM_BUNDLED_ARCHIVES "")
function(mambosim_bundled_archive out archive root)
  if(root)
    get_filename_component(_name "${archive}" NAME)
    set_property(GLOBAL APPEND PROPERTY MAMBOSIM_BUNDLED_ARCHIVES "${archive}")
    set(${out} "$<BUILD_INTERFACE:${archive}>$<INSTALL_INTERFACE:\${_IMPORT_PREFIX}/${CMAKE_INSTALL_LIBDIR}/mambosim/${_name}>" PARENT_SCOPE)
  else()
    set(${out} "${archive}" PARENT_SCOPE)
  endif()
endfunction()

set(_mambosim_sundials_components cvode nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint sunnonlinsolnewton)

# MAMBOSIM_SUNDIALS_ROOT: a prefix holding lib/libsundials_*.a and include/ of the same SUNDIALS
# version as Debian's libsundials-dev, built with optimisation by scripts/build-sundials (which
# scripts/build runs and passes here). Empty: Debian's archives, compiled at -O0.
set(MAMBOSIM_SUNDIALS_ROOT "" CACHE PATH "Prefix of SUNDIALS static archives built by scripts/build-sundials (empty: Debian's)")

# SUNDIALS' own *_static CMake targets cannot be used: Debian's sunlinsoldense_static depends on
# sunmatrixdense_shared. The archives are linked by path, dependents before their dependencies.
set(MAMBOSIM_SUNDIALS_LIBS "")
set(MAMBOSIM_SUNDIALS_INCLUDE_DIRS "")
if(MAMBOSIM_STATIC_DEPS)
  find_library(MAMBOSIM_YAML_CPP_ARCHIVE NAMES libyaml-cpp.a)
  set(_missing "")
  if(NOT MAMBOSIM_YAML_CPP_ARCHIVE)
    list(APPEND _missing libyaml-cpp.a)
  endif()
  if(MAMBOSIM_SUNDIALS_ROOT)
    set(_sundials_hints HINTS "${MAMBOSIM_SUNDIALS_ROOT}/lib" NO_DEFAULT_PATH)
    set(_sundials_origin "${MAMBOSIM_SUNDIALS_ROOT}")
  else()
    set(_sundials_hints "")
    set(_sundials_origin "Debian's libsundials-dev")
  endif()
  foreach(_c IN LISTS _mambosim_sundials_components)
    unset(_archive)
    find_library(_archive NAMES libsundials_${_c}.a ${_sundials_hints} NO_CACHE)
    if(_archive)
      mambosim_bundled_archive(_archive "${_archive}" "${MAMBOSIM_SUNDIALS_ROOT}")
      list(APPEND MAMBOSIM_SUNDIALS_LIBS "${_archive}")
    else()
      list(APPEND _missing libsundials_${_c}.a)
    endif()
  endforeach()
  if(_missing)
    message(FATAL_ERROR "MAMBOSIM_STATIC_DEPS=ON needs the static archives ${_missing} "
                        "(from ${_sundials_origin}; Debian: libyaml-cpp-dev, libsundials-dev); configure with -DMAMBOSIM_STATIC_DEPS=OFF to link shared libraries")
  endif()
  if(MAMBOSIM_SUNDIALS_ROOT)
    # The headers (sundials_config.h included) of the archives linked, ahead of /usr/include;
    # for the targets that include SUNDIALS headers (lib/mambosim/integrate and its kernel test).
    set(MAMBOSIM_SUNDIALS_INCLUDE_DIRS "${MAMBOSIM_SUNDIALS_ROOT}/include")
  endif()
  message(STATUS "SUNDIALS: static archives from ${_sundials_origin}")
  list(APPEND MAMBOSIM_SUNDIALS_LIBS m)
else()
  foreach(_c IN LISTS _mambosim_sundials_components)
    list(APPEND MAMBOSIM_SUNDIALS_LIBS SUNDIALS::${_c}_shared)
  endforeach()
endif()

if(MAMBOSIM_STATIC_DEPS)
  # yaml-cpp's CMake package describes only its shared library; the archive sits beside it and
  # its headers are on the system include path. Debian's archive is not position-independent, so a
  # shared object (the Python extension) cannot contain it: a target with the property
  # MAMBOSIM_SHARED_YAML_CPP set links the shared library instead. The property is read on the
  # target being linked ($<TARGET_PROPERTY:...> in a link interface is the consumer's), so the
  # executable, which does not set it, links exactly as before.
  set(MAMBOSIM_YAML_CPP_LIBS "$<IF:$<BOOL:$<TARGET_PROPERTY:MAMBOSIM_SHARED_YAML_CPP>>,yaml-cpp,${MAMBOSIM_YAML_CPP_ARCHIVE}>")
  set(MAMBOSIM_FMT_LIBS fmt::fmt-header-only)
else()
  set(MAMBOSIM_YAML_CPP_LIBS yaml-cpp)
  set(MAMBOSIM_FMT_LIBS fmt::fmt)
endif()

# NLopt, the derivative-free optimisers of `mambosim tune` (lib/mambosim/tune). Debian ships it only as a
# shared library; a static mambosim links the position-independent archive that
# scripts/build-nlopt builds from Debian's source package (MAMBOSIM_NLOPT_ROOT, passed by
# scripts/build; empty: an archive on the system path, if the distribution has one).
set(MAMBOSIM_NLOPT_ROOT "" CACHE PATH "Prefix of the NLopt static archive built by scripts/build-nlopt")
if(MAMBOSIM_STATIC_DEPS)
  if(MAMBOSIM_NLOPT_ROOT)
    find_library(MAMBOSIM_NLOPT_ARCHIVE NAMES libnlopt.a HINTS "${MAMBOSIM_NLOPT_ROOT}/lib" NO_DEFAULT_PATH NO_CACHE)
    set(MAMBOSIM_NLOPT_INCLUDE_DIRS "${MAMBOSIM_NLOPT_ROOT}/include")
  else()
    find_library(MAMBOSIM_NLOPT_ARCHIVE NAMES libnlopt.a NO_CACHE)
    set(MAMBOSIM_NLOPT_INCLUDE_DIRS "")
  endif()
  if(NOT MAMBOSIM_NLOPT_ARCHIVE)
    message(FATAL_ERROR "MAMBOSIM_STATIC_DEPS=ON needs NLopt's static archive libnlopt.a, which Debian does not ship: "
                        "run scripts/build-nlopt and pass its output as -DMAMBOSIM_NLOPT_ROOT=... (scripts/build does), "
                        "or configure with -DMAMBOSIM_STATIC_DEPS=OFF to link Debian's libnlopt.so")
  endif()
  message(STATUS "NLopt: static archive ${MAMBOSIM_NLOPT_ARCHIVE}")
  mambosim_bundled_archive(_nlopt_archive "${MAMBOSIM_NLOPT_ARCHIVE}" "${MAMBOSIM_NLOPT_ROOT}")
  set(MAMBOSIM_NLOPT_LIBS "${_nlopt_archive}" m)
else()
  find_package(NLopt 2.7 REQUIRED)
  set(MAMBOSIM_NLOPT_LIBS NLopt::nlopt)
  set(MAMBOSIM_NLOPT_INCLUDE_DIRS "")
endif()

# mambosim_static_executable(TARGET): links every library into TARGET but the C library when
# MAMBOSIM_STATIC_DEPS is on: SUNDIALS, yaml-cpp, NLopt, libstdc++ and libgcc from archives, libc and
# libm shared. Only the C library is loaded at start (a fully dynamic mambosim loads nine shared
# objects, about 4 ms a process; this one starts within a fraction of a millisecond of the fully
# static PIE it replaced), and a process with the dynamic loader can dlopen controller plugins
# (<mambosim/plugin.h>): a fully static executable cannot load a shared library that uses libc
# and threads (glibc's static dlopen crashes in the plugin's first call on another thread).
function(mambosim_static_executable target)
  if(MAMBOSIM_STATIC_DEPS)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endfunction()

# libmatio, the MAT v5 reader of flight logs (lib/mambosim/log, privately): Debian's libmatio-dev.
# Debian builds it with MAT v7.3 (HDF5) support, so its archive needs HDF5's, szip's and zlib's;
# the static executable links all of them (only mambosim's log reader calls into them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
if(MAMBOSIM_STATIC_DEPS)
  find_library(MAMBOSIM_MATIO_ARCHIVE NAMES libmatio.a NO_CACHE)
  find_library(MAMBOSIM_HDF5_ARCHIVE NAMES libhdf5.a HINTS ${MATIO_STATIC_LIBRARY_DIRS} ${MATIO_LIBRARY_DIRS} NO_CACHE)
  find_library(MAMBOSIM_SZ_ARCHIVE NAMES libsz.a NO_CACHE)
  find_library(MAMBOSIM_AEC_ARCHIVE NAMES libaec.a NO_CACHE)
  find_library(MAMBOSIM_Z_ARCHIVE NAMES libz.a NO_CACHE)
  foreach(_a MAMBOSIM_MATIO_ARCHIVE MAMBOSIM_HDF5_ARCHIVE MAMBOSIM_SZ_ARCHIVE MAMBOSIM_AEC_ARCHIVE MAMBOSIM_Z_ARCHIVE)
    if(NOT ${_a})
      message(FATAL_ERROR "MAMBOSIM_STATIC_DEPS=ON needs ${_a} (Debian: libmatio-dev, libhdf5-dev, libaec-dev, zlib1g-dev); "
                          "configure with -DMAMBOSIM_STATIC_DEPS=OFF to link shared libraries")
    endif()
  endforeach()
  set(MAMBOSIM_MATIO_LIBS ${MAMBOSIM_MATIO_ARCHIVE} ${MAMBOSIM_HDF5_ARCHIVE} ${MAMBOSIM_SZ_ARCHIVE} ${MAMBOSIM_AEC_ARCHIVE}
                          ${MAMBOSIM_Z_ARCHIVE} ${CMAKE_DL_LIBS} m)
  set(MAMBOSIM_MATIO_INCLUDE_DIRS ${MATIO_INCLUDE_DIRS})
else()
  set(MAMBOSIM_MATIO_LIBS PkgConfig::MATIO)
  set(MAMBOSIM_MATIO_INCLUDE_DIRS "")
endif()
