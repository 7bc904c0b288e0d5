# The vision wing: OpenCV adapters for the room-awareness perception (cv::Mat views, colour conversions,
# tile drawing). The perception itself is header-only in the core.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(reorient_vision STATIC opencv_image.cpp)
add_library(reorient::vision ALIAS reorient_vision)
target_include_directories(reorient_vision PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# The public header takes cv::Mat, so users link OpenCV core too.
target_link_libraries(reorient_vision PUBLIC reorient::core opencv_core PRIVATE opencv_imgproc)
target_compile_options(reorient_vision PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_vision PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME vision)

# Installed as the package component `vision` (its dependencies: cmake/reorientConfig.cmake.in).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_vision EXPORT reorient-vision-targets)
install(EXPORT reorient-vision-targets FILE reorient-vision-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
