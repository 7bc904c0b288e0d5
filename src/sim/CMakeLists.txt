# The simulator wing: a procedurally generated room around the field and a ray-casting renderer of the
# robot's camera image, and the percept simulators.

# The percept simulators (simulate_percepts, simulate_landmark_percepts): header-only on the core, so that
# core-only users (the belief tests) need no OpenCV.
add_library(reorient_sim_percepts INTERFACE)
add_library(reorient::sim_percepts ALIAS reorient_sim_percepts)
target_include_directories(reorient_sim_percepts INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(reorient_sim_percepts INTERFACE reorient::core)
set_target_properties(reorient_sim_percepts PROPERTIES EXPORT_NAME sim_percepts)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(reorient_sim STATIC room.cpp renderer.cpp panorama.cpp conditions.cpp true_camera.cpp)
add_library(reorient::sim ALIAS reorient_sim)
target_sources(reorient_sim PRIVATE camera_response.cpp)
target_sources(reorient_sim PRIVATE people.cpp field_robots.cpp team_ball_world.cpp line_pixels.cpp)
target_include_directories(reorient_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# The public header takes and returns cv::Mat, so users link OpenCV core too.
target_link_libraries(reorient_sim PUBLIC reorient::core reorient::vision opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
target_compile_options(reorient_sim PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_sim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim)

# Map → ArenaGeometry: the only piece of the simulator that reads maps, so the only one that links the map
# wing; reorient::sim itself stays free of CGAL/Ceres.
add_library(reorient_sim_map STATIC arena_map.cpp)
add_library(reorient::sim_map ALIAS reorient_sim_map)
target_link_libraries(reorient_sim_map PUBLIC reorient::sim reorient::symmetry)
target_compile_options(reorient_sim_map PRIVATE ${REORIENT_WARNINGS})
set_target_properties(reorient_sim_map PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim_map)

# Installed as two package components (their dependencies: cmake/reorientConfig.cmake.in): `sim`, free of
# the map libraries, and `sim_map`, which adds the map wing (component `symmetry`). The headers of both
# are installed with `sim`.
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reorient_sim reorient_sim_percepts EXPORT reorient-sim-targets)
install(EXPORT reorient-sim-targets FILE reorient-sim-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
install(TARGETS reorient_sim_map EXPORT reorient-sim_map-targets)
install(EXPORT reorient-sim_map-targets FILE reorient-sim_map-targets.cmake NAMESPACE reorient::
  DESTINATION ${REORIENT_INSTALL_CMAKEDIR})
