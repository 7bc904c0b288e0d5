# Peer programs (docs/experiments.md, "Beside MRPT"): the trials and the MCL step benchmark with another
# library's localization in place of the reference MCL. Optional (-DREORIENT_PEERS=ON), built only where
# that library's Debian package is installed (scripts/peers installs it); not part of the default build or CI.
find_package(mrpt-slam QUIET)
if(NOT mrpt-slam_FOUND)
  message(WARNING "reorient: REORIENT_PEERS=ON but MRPT (Debian: libmrpt-dev) is not installed: no peer programs")
  return()
endif()
message(STATUS "reorient: peer programs with MRPT ${mrpt-slam_VERSION}")

add_library(reorient_peer_mrpt_localization STATIC mrpt/mrpt_localization.cpp)
target_include_directories(reorient_peer_mrpt_localization PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mrpt)
target_link_libraries(reorient_peer_mrpt_localization PUBLIC reorient::trials mrpt::slam)
target_compile_options(reorient_peer_mrpt_localization PRIVATE ${REORIENT_WARNINGS})

add_executable(reorient_peer_mrpt mrpt/main.cpp)
target_link_libraries(reorient_peer_mrpt PRIVATE reorient_peer_mrpt_localization reorient::cli_trials)
target_compile_options(reorient_peer_mrpt PRIVATE ${REORIENT_WARNINGS})

find_package(benchmark REQUIRED)
add_executable(reorient_peer_bench mrpt/bench.cpp ${PROJECT_SOURCE_DIR}/tests/bench/mcl_bench.cpp
  ${PROJECT_SOURCE_DIR}/tests/bench/bench_main.cpp)
target_include_directories(reorient_peer_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench)
target_link_libraries(reorient_peer_bench PRIVATE reorient_peer_mrpt_localization benchmark::benchmark)
target_compile_options(reorient_peer_bench PRIVATE ${REORIENT_WARNINGS})
