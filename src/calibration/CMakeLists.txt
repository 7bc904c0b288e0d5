# The calibration wing (docs/calibration.md), solved with Ceres: where the camera sits on the head, and the
# histogram cylinder fitted to the hall.
find_package(Ceres REQUIRED)

add_library(reorient_calibration STATIC camera_calibration.cpp confidence_calibration.cpp cylinder_calibration.cpp)
add_library(reorient::calibration ALIAS reorient_calibration)
target_include_directories(reorient_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(reorient_calibration PUBLIC reorient::core PRIVATE Ceres::ceres)
target_compile_options(reorient_calibration PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_calibration PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME calibration)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_calibration EXPORT reorient-calibration-targets)
install(EXPORT reorient-calibration-targets FILE reorient-calibration-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
