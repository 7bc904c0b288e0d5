# The trials wing: closed-loop experiments — scenarios, one trial through the simulator,
# MCL, room-awareness and the reorientation controller, and multi-threaded batches of trials.
find_package(Threads REQUIRED)
# plots.cpp draws (imgproc) and writes PNG files (imgcodecs) for `reorient simulate`.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(reorient_trials STATIC scenario.cpp trial.cpp world.cpp batch.cpp plots.cpp stream.cpp replay.cpp)
add_library(reorient::trials ALIAS reorient_trials)
target_include_directories(reorient_trials PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(reorient_trials PUBLIC reorient::sim reorient::vision reorient::config reorient::core PRIVATE reorient::sim_map reorient::sim_percepts reorient::symmetry Threads::Threads opencv_imgproc opencv_imgcodecs)
target_compile_options(reorient_trials PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_trials PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME trials)
# The hexagonal arena scenario reads the bundled map from the source tree.
target_compile_definitions(reorient_trials PRIVATE REORIENT_MAPS_DIR="${PROJECT_SOURCE_DIR}/examples/maps")

# Installed as the package component `trials` (its dependencies: cmake/reorientConfig.cmake.in).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_trials EXPORT reorient-trials-targets)
install(EXPORT reorient-trials-targets FILE reorient-trials-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
