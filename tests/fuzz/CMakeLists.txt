# libFuzzer targets for the map readers (REORIENT_FUZZ=ON, clang only; scripts/fuzz builds and runs them).
# The reader sources alone are compiled here, with coverage, ASan and UBSan: the analysis (CGAL, Ceres) is
# not needed to read a map and would only slow the build.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Internal asserts stay on (Eigen's too): a failed assert is a finding like any other.
set(REORIENT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
  -g -UNDEBUG)

set(readers ${PROJECT_SOURCE_DIR}/symmetry/src)
add_library(reorient_fuzz_readers STATIC
  ${readers}/map.cpp
  ${readers}/reader_support.cpp
  ${readers}/wkt_reader.cpp
  ${readers}/geojson_reader.cpp
  ${readers}/ros_grid_reader.cpp)
target_include_directories(reorient_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/symmetry/include PRIVATE ${readers})
target_link_libraries(reorient_fuzz_readers PUBLIC reorient::core
  PRIVATE ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(reorient_fuzz_readers PRIVATE ${REORIENT_WARNINGS} -fsanitize=fuzzer-no-link
  ${REORIENT_FUZZ_SANITIZERS})

foreach(target wkt_fuzz geojson_fuzz ros_grid_fuzz)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE reorient_fuzz_readers)
  target_compile_options(${target} PRIVATE ${REORIENT_WARNINGS} -fsanitize=fuzzer ${REORIENT_FUZZ_SANITIZERS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
endforeach()
