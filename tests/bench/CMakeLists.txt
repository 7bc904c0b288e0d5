find_package(benchmark REQUIRED)
add_executable(reorient_bench bench_main.cpp symmetry_group_bench.cpp analyze_bench.cpp reorientation_bench.cpp room_awareness_bench.cpp arena_bench.cpp loop_bench.cpp render_bench.cpp mcl_bench.cpp room_awareness_frame_bench.cpp)
target_link_libraries(reorient_bench PRIVATE reorient::symmetry benchmark::benchmark)
target_include_directories(reorient_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_CURRENT_SOURCE_DIR}/../symmetry)
target_compile_options(reorient_bench PRIVATE ${REORIENT_WARNINGS})
# The arena benchmark renders frames and reads the bundled arena map.
target_link_libraries(reorient_bench PRIVATE reorient::sim_map reorient::sim_percepts reorient::vision)
target_compile_definitions(reorient_bench PRIVATE REORIENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
