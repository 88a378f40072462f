cmake_minimum_required(VERSION 3.20)
project(syncseg VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Phase synchronization and segregation in a vibrated granular bilayer")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SYNCSEG_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SYNCSEG_BUILD_TOOLS "Build the syncseg command-line program" ON)
option(SYNCSEG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)

# Dependencies: Debian packages only (see README, set-up).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL 2.7 REQUIRED)
find_package(Boost 1.74 REQUIRED)

# Warnings and sanitizers are attached per target through this interface library,
# never as global flags; it is not installed or exported.
add_library(syncseg_build_flags INTERFACE)
target_compile_options(syncseg_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(SYNCSEG_SANITIZE)
  target_compile_options(syncseg_build_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(syncseg_build_flags INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(core)
add_subdirectory(ps_analysis)
add_subdirectory(edmd)

if(SYNCSEG_BUILD_TOOLS)
  add_subdirectory(tools)
endif()

if(SYNCSEG_BUILD_TESTS)
  # Only the tests use NLopt (an independent orbit search to check ps_analysis against).
  find_package(NLopt 2.7 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# Export syncseg::core (and the other libraries) for find_package(syncseg).
include(CMakePackageConfigHelpers)
set(SYNCSEG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/syncseg)
install(EXPORT syncsegTargets NAMESPACE syncseg:: DESTINATION ${SYNCSEG_CMAKE_DIR})
configure_package_config_file(tools/cmake/syncsegConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/syncsegConfig.cmake INSTALL_DESTINATION ${SYNCSEG_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/syncsegConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/syncsegConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/syncsegConfigVersion.cmake
        DESTINATION ${SYNCSEG_CMAKE_DIR})
