find_package(Catch2 2 REQUIRED)
find_package(rapidcheck REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
include(Catch)

add_library(reorient_test_main STATIC support/catch_main.cpp)
target_link_libraries(reorient_test_main PUBLIC Catch2::Catch2 rapidcheck_catch rapidcheck)
target_include_directories(reorient_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# reorient_test(NAME SOURCES file... LIBS target...): one Catch2 + RapidCheck executable, its test cases
# registered with ctest one by one.
function(reorient_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} reorient_test_main)
  target_compile_options(${name} PRIVATE ${REORIENT_WARNINGS})
  target_compile_definitions(${name} PRIVATE REORIENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(${name})
endfunction()

# One executable per layer; the test tree mirrors the include tree.
reorient_test(core_tests LIBS reorient::core SOURCES
  core/angle_test.cpp
  core/pose2_test.cpp
  core/symmetry_group_test.cpp
  core/two_point_rigid_fit_test.cpp
  core/enum_names_test.cpp)

reorient_test(belief_tests LIBS reorient::core reorient::sim_percepts SOURCES
  belief/reorientation_test.cpp
  belief/foreign_particle_test.cpp
  belief/mcl_models_test.cpp
  belief/mcl_test.cpp
  belief/mcl_tracking_test.cpp
  belief/outlier_mixture_test.cpp
  belief/distance_grid_test.cpp
  belief/camera_deviation_test.cpp)

reorient_test(symmetry_tests LIBS reorient::symmetry ${OpenCV_LIBS} SOURCES
  symmetry/map_model_test.cpp
  symmetry/wkt_reader_test.cpp
  symmetry/geojson_reader_test.cpp
  symmetry/ros_grid_reader_test.cpp
  symmetry/readers_test.cpp
  symmetry/reader_fuzz_regressions_test.cpp
  symmetry/analyze_test.cpp
  symmetry/analyze_properties_test.cpp
  symmetry/analyze_representation_test.cpp
  symmetry/analyze_grid_test.cpp
  symmetry/bundled_maps_test.cpp)
target_compile_definitions(symmetry_tests PRIVATE REORIENT_MAKE_MAPS="$<TARGET_FILE:reorient_make_maps>")
add_dependencies(symmetry_tests reorient_make_maps)

# The room-awareness feature (core only).
reorient_test(room_awareness_tests LIBS reorient::core SOURCES
  room_awareness/perception_test.cpp
  room_awareness/allocation_counter.cpp
  room_awareness/view_filter_test.cpp
  room_awareness/features_test.cpp
  room_awareness/twin_contrast_test.cpp
  room_awareness/twin_likelihood_test.cpp
  room_awareness/look_direction_test.cpp
  room_awareness/components_test.cpp
  room_awareness/established_tiles_only_test.cpp
  room_awareness/background_model_test.cpp)

# The OpenCV vision wing (cv::Mat views, colour conversions, tile drawing).
reorient_test(vision_tests LIBS reorient::vision ${OpenCV_LIBS} SOURCES room_awareness/vision_test.cpp)

# The behaviour layer (core only): the reorientation controller and the ReorientableLocalization requirements.
reorient_test(behaviour_tests LIBS reorient::core SOURCES
  behaviour/reorientation_controller_test.cpp
  behaviour/reorientable_localization_test.cpp)

# The plotting wing's plain-data pictures.
reorient_test(plots_tests LIBS reorient::plots ${OpenCV_LIBS} SOURCES plots/map_symmetry_plot_test.cpp plots/series_test.cpp plots/bars_test.cpp)

# The simulator wing: room generation and the ray-casting renderer, with the room-awareness integration.
reorient_test(sim_tests LIBS reorient::sim ${OpenCV_LIBS} SOURCES sim/renderer_test.cpp sim/camera_deviation_sim_test.cpp)
target_sources(sim_tests PRIVATE sim/camera_response_test.cpp)

# The trials wing: closed-loop reorientation trials and their batches.
reorient_test(trials_tests LIBS reorient::trials SOURCES trials/trials_test.cpp trials/stream_tests.cpp trials/scenario_tests.cpp
  trials/peer_localization_test.cpp trials/batch_test.cpp
  trials/halls_test.cpp trials/conditions_test.cpp trials/team_ball_trial_test.cpp trials/calibrate_trial_test.cpp)

# Finding the bundled data (source tree, installed share directory, REORIENT_DATA_DIR).
reorient_test(data_tests LIBS reorient::data SOURCES data/data_path_test.cpp)

# The command-line tool, end to end.
reorient_test(cli_tests LIBS reorient::cli_trials SOURCES cli/cli_test.cpp cli/batch_json_test.cpp)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(cli_tests PRIVATE REORIENT_CLI="$<TARGET_FILE:reorient>")
target_link_libraries(cli_tests PRIVATE ${OpenCV_LIBS})
add_dependencies(cli_tests reorient)

if(REORIENT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The configuration wing: the strict YAML field reader and the robot configuration files.
reorient_test(config_tests LIBS reorient::config SOURCES config/yaml_fields_test.cpp config/robot_config_test.cpp
  config/thesis_mode_test.cpp)

# Landmark localization (core) and the map → landmark-map conversion (map wing): the hexagonal arena.
reorient_test(landmark_tests LIBS reorient::symmetry reorient::sim_percepts SOURCES
  belief/landmark_tests.cpp symmetry/landmark_map_test.cpp)

# Arena worlds in the simulator (the map → arena conversion lives in reorient::sim_map).
target_sources(sim_tests PRIVATE sim/arena_test.cpp)
target_link_libraries(sim_tests PRIVATE reorient::sim_map)

# ReorientingLocalization on rendered SPL images: the per-frame cycle, its events and the wrong-side start.
reorient_test(reorienting_localization_tests LIBS reorient::sim reorient::sim_percepts reorient::vision ${OpenCV_LIBS}
  SOURCES behaviour/reorienting_localization_test.cpp)

# The SPL/NAO demo end to end: it exits 0 only when it flipped and ended on the true side.
add_test(NAME spl_nao_demo COMMAND reorient_spl_nao --out ${CMAKE_BINARY_DIR}/test_spl_nao_demo)
# The thesis' pipeline alone (no ball) runs in the ideal world: in the realistic one it fails in about half
# of the trials (docs/trials.md), so a single seed there would test the seed, not the wiring.
add_test(NAME spl_nao_demo_thesis_no_ball COMMAND reorient_spl_nao --no-ball --conditions ideal
  --config ${PROJECT_SOURCE_DIR}/examples/spl_nao/config/thesis.yaml --out ${CMAKE_BINARY_DIR}/test_spl_nao_demo_thesis_no_ball)

# Twin similarity of generated rooms (a hall that looks alike from the field's twin poses).
target_sources(sim_tests PRIVATE sim/room_twin_test.cpp sim/panorama_test.cpp)
target_sources(sim_tests PRIVATE sim/people_test.cpp sim/field_robots_test.cpp sim/team_ball_world_test.cpp)
reorient_test(calibration_tests LIBS reorient::calibration reorient::sim SOURCES calibration/camera_calibration_test.cpp
  calibration/confidence_calibration_test.cpp calibration/cylinder_calibration_test.cpp)
