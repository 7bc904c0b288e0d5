# Map generator: writes the bundled maps of examples/maps/ (the ROS occupancy grid among them).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
add_executable(reorient_make_maps maps/make_maps.cpp)
target_link_libraries(reorient_make_maps PRIVATE reorient::core ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_compile_options(reorient_make_maps PRIVATE ${REORIENT_WARNINGS})

# Reorientation commands on a team's own particle struct (no copy, no wrapper).
add_executable(reorient_example_own_filter own_filter/main.cpp)
target_link_libraries(reorient_example_own_filter PRIVATE reorient::core)
target_compile_options(reorient_example_own_filter PRIVATE ${REORIENT_WARNINGS})

# The simulator's camera image with the projected room-awareness tiles: reorient_example_render_frame OUTDIR.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_executable(reorient_example_render_frame sim/render_frame.cpp)
target_link_libraries(reorient_example_render_frame PRIVATE reorient::sim reorient::vision ${OpenCV_LIBS})
target_compile_options(reorient_example_render_frame PRIVATE ${REORIENT_WARNINGS})

# The SPL/NAO reference instantiation: spl_nao_localization.hpp is the robot side a team copies; main.cpp
# drives it from the simulator and writes the plots (the README's main command). Its default configuration
# is the bundled spl_nao/config/ours.yaml (reorient::data_path; installed by src/data/CMakeLists.txt).
find_package(CLI11 REQUIRED)
add_executable(reorient_spl_nao spl_nao/main.cpp)
target_link_libraries(reorient_spl_nao PRIVATE reorient::plots reorient::config reorient::sim reorient::sim_percepts
  reorient::vision reorient::data CLI11::CLI11 ${OpenCV_LIBS})
target_compile_options(reorient_spl_nao PRIVATE ${REORIENT_WARNINGS})

# How alike a tile looks to itself over a scenario's trials (docs/room-awareness.md, "Light normalisation").
find_package(nlohmann_json 3 REQUIRED)
add_executable(reorient_tile_spread tile_spread/main.cpp)
target_link_libraries(reorient_tile_spread PRIVATE reorient::trials reorient::config CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_options(reorient_tile_spread PRIVATE ${REORIENT_WARNINGS})

# The camera calibration on simulated head sweeps (docs/calibration.md).
add_executable(reorient_calibration_sweep calibration_sweep/main.cpp)
target_link_libraries(reorient_calibration_sweep PRIVATE reorient::calibration reorient::sim CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_options(reorient_calibration_sweep PRIVATE ${REORIENT_WARNINGS})

# The cylinder calibration in generated halls (docs/calibration.md, "The cylinder").
add_executable(reorient_cylinder_fit cylinder_fit/main.cpp)
target_link_libraries(reorient_cylinder_fit PRIVATE reorient::calibration reorient::sim CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_options(reorient_cylinder_fit PRIVATE ${REORIENT_WARNINGS})

# Another library's localization in the trials and the step benchmark (docs/experiments.md).
if(REORIENT_PEERS)
  add_subdirectory(peers)
endif()
