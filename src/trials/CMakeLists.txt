# The trials wing: closed-loop experiments, one file pair per job — the scenario and its file format, the
# worlds, the simulated body and its events, the frame record, one trial through the simulator, MCL,
# room-awareness and the reorientation controller, multi-threaded batches, the plots of a trial (drawn by
# reorient::plots), `reorient simulate`'s orchestration, recorded streams and replay.
find_package(Threads REQUIRED)

add_library(reorient_trials STATIC scenario.cpp scenario_file.cpp world.cpp body.cpp frame_record.cpp trial.cpp
  batch.cpp plots.cpp simulate.cpp stream.cpp replay.cpp)
add_library(reorient::trials ALIAS reorient_trials)
target_include_directories(reorient_trials PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(reorient_trials PUBLIC reorient::calibration reorient::plots reorient::sim reorient::vision reorient::config reorient::core
  PRIVATE reorient::data reorient::sim_map reorient::sim_percepts reorient::symmetry Threads::Threads)
target_compile_options(reorient_trials PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_trials PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME trials)

# Installed as the package component `trials` (its dependencies: cmake/reorientConfig.cmake.in).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_trials EXPORT reorient-trials-targets)
install(EXPORT reorient-trials-targets FILE reorient-trials-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
