# Compiled wings and the command-line tool.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# `reorient trials` and what it shares with `merge`, `table`, `simulate` and the peer programs
# (examples/peers): the world options and the batch JSON.
add_library(reorient_cli_trials STATIC cli/trials_command.cpp cli/world_options.cpp cli/batch_json.cpp
  cli/exit_code.cpp)
add_library(reorient::cli_trials ALIAS reorient_cli_trials)
target_include_directories(reorient_cli_trials PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reorient_cli_trials PUBLIC reorient::trials CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(reorient_cli_trials PRIVATE ${REORIENT_WARNINGS})

add_executable(reorient cli/main.cpp cli/analyze_command.cpp cli/simulate_command.cpp cli/replay_command.cpp
  cli/merge_command.cpp
  cli/table_command.cpp
  cli/plot_command.cpp
  cli/calibrate_command.cpp
  cli/calibrate_camera_command.cpp
  cli/calibrate_cylinder_command.cpp
  cli/calibrate_confidences_command.cpp)
target_include_directories(reorient PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reorient PRIVATE reorient::cli_trials reorient::symmetry reorient::trials reorient::plots CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_options(reorient PRIVATE ${REORIENT_WARNINGS})
add_subdirectory(data)
add_subdirectory(vision)
add_subdirectory(sim)
add_subdirectory(plots)
add_subdirectory(calibration)
add_subdirectory(trials)
add_subdirectory(config)
