#pragma once
/// @file
/// Writing a run's plots and history into an output directory: PNG files, the three plots of one drawn
/// frame, and the per-frame history as CSV.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/plots/frame.hpp"

namespace reorient::plots {

/// cv::imwrite as PNG; InputError naming the path when it cannot be written.
void write_png(const std::string& path, const cv::Mat& image);

/// Creates `dir` if missing and checks that a file can be written there; InputError naming `dir`
/// (messages start with `context`, e.g. the command's name) otherwise.
void prepare_output_dir(const std::string& dir, const std::string& context);

/// Writes field_TAG.png (`field`: plot_field or plot_arena of the frame), cylinder_TAG.png and
/// camera_TAG.png of one frame into `dir`; returns their paths in that order.
std::vector<std::string> write_frame_plots(const std::filesystem::path& dir, const std::string& tag,
                                           const cv::Mat& field, const Cylinder<double>& cylinder,
                                           const Frame& frame);

/// history.csv: header `frame,time_s,phase,true_x,true_y,true_theta,est_x,est_y,est_theta,c_0…,
/// evidence_available,command,m,train_background`, then one line per frame.
void write_history_csv(const std::vector<Frame>& frames, std::ostream& out);

}  // namespace reorient::plots
