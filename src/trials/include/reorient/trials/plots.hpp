#pragma once
/// @file
/// Plots of one recorded trial for `reorient simulate` (docs/trials.md), drawn with OpenCV
/// only: the confidence history with its command marks (thesis Fig. 3.23), the field with the MCL
/// particles, the unrolled cylinder with the view particles (Fig. 3.22a) and the camera image with the
/// projected tiles (Fig. 3.8 / 3.22b); plus the per-frame history as CSV.

#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/trials/trial.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::trials {

/// c_m over time for every m, with the training/trial boundary and every command marked and labelled.
/// `records` in frame order (the particle and image fields are not used). InvalidArgument when empty.
cv::Mat plot_confidence_history(const std::vector<FrameRecord>& records, const std::string& title);

/// Top view of the field lines, goal posts and penalty marks, the MCL particles as short arrows (darker =
/// heavier), the true pose and the estimate as large arrows, with a legend.
cv::Mat plot_field(const SplFieldModel<double>& field, const FrameRecord& record);

/// The same for the world of a trial: the SPL field, or an arena (floor, walls, pillars, the landmarks
/// of its localization, the symmetry centre as a cross).
cv::Mat plot_field(const TrialWorld& world, const FrameRecord& record);

/// The cylinder wall unrolled (polar angle left to right, height bottom to top, the columns × rows tile
/// grid), perceived tiles shaded, view particles as dots (area ∝ weight), the expected view points of the
/// estimate and its twins with their confidence windows, and the true camera's view point.
cv::Mat plot_cylinder(const Cylinder<double>& cylinder, const FrameRecord& record);

/// The record's camera image enlarged to a readable size with its projected tiles (visible red, excluded
/// amber) and a caption. InvalidArgument when the record carries no image.
cv::Mat plot_camera(const FrameRecord& record);

/// history.csv: header `frame,time_s,phase,true_x,true_y,true_theta,est_x,est_y,est_theta,c_0…,
/// evidence_available,command,m,train_background`, then one line per record.
void write_history_csv(const std::vector<FrameRecord>& records, std::ostream& out);

/// cv::imwrite as PNG; InputError naming the path when it cannot be written.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace reorient::trials
