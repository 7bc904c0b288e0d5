#pragma once
/// @file
/// PNG plots of a reorienting localization's frames, drawn with OpenCV only: the confidence history with
/// its command marks (thesis Fig. 3.23), the SPL field or an arena with the MCL particles, the unrolled
/// cylinder with the view particles (Fig. 3.22a) and the camera image with the projected tiles (Fig. 3.8 /
/// 3.22b). Every plot carries a title, labelled axes or a legend, so that it reads without this code.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/plots/frame.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/world/landmark_map.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::plots {

/// c_m over time for every m, with the training/trial boundary and every command marked and labelled.
/// Reads time, confidence, evidence_available and decision of `frames` (in frame order). InvalidArgument
/// when empty.
cv::Mat plot_confidence_history(const std::vector<Frame>& frames, const std::string& title);

/// Top view of the field lines, goal posts and penalty marks, the MCL particles as short arrows (darker =
/// heavier), the true pose and the estimate as large arrows, with a legend.
cv::Mat plot_field(const SplFieldModel<double>& field, const Frame& frame);

/// The same for an arena: floor, walls, pillars, the landmarks of its localization (null: none) and the
/// symmetry centre as a cross.
cv::Mat plot_arena(const sim::ArenaGeometry& arena, const LandmarkMap<double>* landmarks,
                   const Eigen::Vector2d& symmetry_center, const Frame& frame);

/// The cylinder wall unrolled (polar angle left to right, height bottom to top, the columns × rows tile
/// grid), perceived tiles shaded, view particles as dots (area ∝ weight), the expected view points of the
/// estimate and its twins with their confidence windows, and the true camera's view point.
cv::Mat plot_cylinder(const Cylinder<double>& cylinder, const Frame& frame);

/// The frame's camera image enlarged to a readable size with its projected tiles (visible red, excluded
/// amber) and a caption. InvalidArgument when the frame carries no image.
cv::Mat plot_camera(const Frame& frame);

}  // namespace reorient::plots
