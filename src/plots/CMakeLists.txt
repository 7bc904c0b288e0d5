# The plotting wing: PNG plots of a reorienting localization's frames — the confidence history (thesis
# Fig. 3.23), the field or an arena with the MCL particles, the unrolled cylinder with the view particles
# (Fig. 3.22a), the camera image with the projected tiles (Fig. 3.8 / 3.22b) — and the per-frame history
# as CSV, drawn with OpenCV only. It knows no trial: the SPL/NAO demo and the trials wing both draw with it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(reorient_plots STATIC drawing.cpp frame.cpp plots.cpp output.cpp reliability.cpp map_symmetry.cpp series.cpp bars.cpp)
add_library(reorient::plots ALIAS reorient_plots)
target_include_directories(reorient_plots PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# The public headers take cv::Mat and the arena geometry of the simulator.
target_link_libraries(reorient_plots PUBLIC reorient::sim reorient::vision reorient::core opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
target_compile_options(reorient_plots PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_plots PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME plots)

# Installed as the package component `plots` (its dependencies: cmake/reorientConfig.cmake.in).
include(GNUInstallDirs)
install(TARGETS reorient_plots EXPORT reorient-plots-targets)
install(EXPORT reorient-plots-targets FILE reorient-plots-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
