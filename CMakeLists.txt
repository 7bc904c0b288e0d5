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
# The peer programs of examples/peers (MRPT's localization in the trials and the MCL benchmark): only where
# libmrpt-dev is installed (scripts/peers), never in the default build or CI.
option(REORIENT_PEERS "Build the peer programs (needs libmrpt-dev)" OFF)
# The header-only core alone (target reorient::core): needs a C++17 compiler, CMake and Eigen, nothing else.
# No wing, example, test or benchmark is configured, so none of their packages is looked for.
option(REORIENT_CORE_ONLY "Configure, build and install only the header-only core (Eigen only)" OFF)
# libFuzzer targets for the map readers (tests/fuzz/, run by scripts/fuzz): a configuration of its own that
# builds them and nothing else, so that a sanitized build stays quick.
option(REORIENT_FUZZ "Build only the map readers' libFuzzer targets (clang, ASan + UBSan)" OFF)

# The one package the top level finds: each wing finds its own in its CMakeLists.txt.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)
# Where every component's exported targets and the package configuration are installed.
set(REORIENT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/reorient)

# --- core: header-only, Eigen only -------------------------------------------------------------
add_library(reorient_core INTERFACE)
add_library(reorient::core ALIAS reorient_core)
target_include_directories(reorient_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(reorient_core INTERFACE Eigen3::Eigen)
target_compile_features(reorient_core INTERFACE cxx_std_17)
set_target_properties(reorient_core PROPERTIES EXPORT_NAME core)

set(REORIENT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

if(REORIENT_CORE_ONLY)
  message(STATUS "reorient: REORIENT_CORE_ONLY: the header-only core alone (no wings, examples, tests, benchmarks)")
elseif(REORIENT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REORIENT_FUZZ needs clang for libFuzzer, found ${CMAKE_CXX_COMPILER_ID}: configure a fresh "
      "build directory with CC=clang CXX=clang++ (scripts/fuzz does)")
  endif()
  message(STATUS "reorient: REORIENT_FUZZ: the map readers' fuzz targets alone (no wings, examples, tests, benchmarks)")
  add_subdirectory(tests/fuzz)
else()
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
endif()

# --- installable package: find_package(reorient [COMPONENTS ...]) --------------------------------------
# One exported targets file per component (reorient-<component>-targets.cmake): the core's here, each
# wing's at the end of its own CMakeLists.txt. reorientConfig.cmake finds a component's dependencies only
# when that component is asked for (docs/architecture.md, "Installing and consuming the package").
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_core EXPORT reorient-core-targets)
install(EXPORT reorient-core-targets FILE reorient-core-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/reorientConfig.cmake.in ${CMAKE_BINARY_DIR}/reorientConfig.cmake
  INSTALL_DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/reorientConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/reorientConfig.cmake ${CMAKE_BINARY_DIR}/reorientConfigVersion.cmake
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
