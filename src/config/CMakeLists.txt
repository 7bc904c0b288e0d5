# The configuration wing: YAML files for the parameters of a robot's reorient stack, and the strict
# YAML field reader every loader (configurations, scenarios) shares.
find_package(yaml-cpp REQUIRED)

add_library(reorient_config STATIC yaml_fields.cpp robot_config.cpp)
add_library(reorient::config ALIAS reorient_config)
target_include_directories(reorient_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# yaml_fields.hpp takes a YAML::Node, so users link yaml-cpp too.
target_link_libraries(reorient_config PUBLIC reorient::core yaml-cpp)
target_compile_options(reorient_config PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_config PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME config)

# Installed as the package component `config` (its dependencies: cmake/reorientConfig.cmake.in).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_config EXPORT reorient-config-targets)
install(EXPORT reorient-config-targets FILE reorient-config-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
