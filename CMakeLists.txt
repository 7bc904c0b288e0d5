cmake_minimum_required(VERSION 3.16)
project(reorient VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(REORIENT_BUILD_TESTS "Build the test suite" ON)
option(REORIENT_BUILD_BENCHMARKS "Build reorient_bench (Google Benchmark)" ON)
option(REORIENT_BUILD_EXAMPLES "Build the examples and the map generator" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- core: header-only, Eigen only -------------------------------------------------------------
add_library(reorient_core INTERFACE)
add_library(reorient::core ALIAS reorient_core)
target_include_directories(reorient_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(reorient_core INTERFACE Eigen3::Eigen)
target_compile_features(reorient_core INTERFACE cxx_std_17)
set_target_properties(reorient_core PROPERTIES EXPORT_NAME core)

set(REORIENT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

add_subdirectory(symmetry)
add_subdirectory(src)
if(REORIENT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(REORIENT_BUILD_TESTS)
  if(NOT REORIENT_BUILD_EXAMPLES)
    message(FATAL_ERROR "REORIENT_BUILD_TESTS needs REORIENT_BUILD_EXAMPLES (the tests regenerate the bundled maps)")
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()

# --- installable package: find_package(reorient) -------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY symmetry/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/vision/include/ src/sim/include/ src/trials/include/ src/config/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_core reorient_symmetry reorient_vision reorient_sim reorient_sim_percepts reorient_sim_map reorient_config reorient_trials EXPORT reorientTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT reorientTargets NAMESPACE reorient:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reorient)
configure_package_config_file(cmake/reorientConfig.cmake.in ${CMAKE_BINARY_DIR}/reorientConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reorient)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/reorientConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/reorientConfig.cmake ${CMAKE_BINARY_DIR}/reorientConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/reorient)
