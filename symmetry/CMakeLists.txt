# The map-analysis wing: map model, readers, CGAL analysis, Ceres refinement.
find_package(CGAL REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The residual evaluation shares its work among the cores (GCC's and Clang's OpenMP runtime).
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(reorient_symmetry STATIC
  src/map.cpp
  src/reader_support.cpp
  src/wkt_reader.cpp
  src/geojson_reader.cpp
  src/ros_grid_reader.cpp
  src/analyze.cpp
  src/landmarks.cpp
  src/analysis/centre_candidates.cpp
  src/analysis/labelled_geometry.cpp
  src/analysis/nearest_geometry.cpp
  src/analysis/refine.cpp
)
add_library(reorient::symmetry ALIAS reorient_symmetry)
target_include_directories(reorient_symmetry PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(reorient_symmetry PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(reorient_symmetry
  PUBLIC reorient::core
  PRIVATE CGAL::CGAL Ceres::ceres ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json)
target_link_libraries(reorient_symmetry PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(reorient_symmetry PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_symmetry PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME symmetry)

# Installed as the package component `symmetry` (its dependencies: cmake/reorientConfig.cmake.in).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_symmetry EXPORT reorient-symmetry-targets)
install(EXPORT reorient-symmetry-targets FILE reorient-symmetry-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
