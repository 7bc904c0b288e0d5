#pragma once
/// @file
/// The plots of a recorded trial (`reorient simulate`, docs/trials.md): the plotting wing's functions
/// (reorient::plots) on FrameRecords, and the field plot of a trial's world.

#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/plots/output.hpp"
#include "reorient/plots/plots.hpp"
#include "reorient/trials/frame_record.hpp"
#include "reorient/trials/world.hpp"

namespace reorient::trials {

// A FrameRecord is a plots::Frame: the plots of one frame and write_png apply as they are.
using plots::plot_camera;
using plots::plot_cylinder;
using plots::plot_field;
using plots::write_png;

/// plots::plot_confidence_history of the records (in frame order). InvalidArgument when empty.
cv::Mat plot_confidence_history(const std::vector<FrameRecord>& records, const std::string& title);

/// The field plot of the trial's world: plots::plot_field for the SPL field, plots::plot_arena (with the
/// landmarks of its localization and the symmetry centre) for an arena.
cv::Mat plot_field(const TrialWorld& world, const FrameRecord& record);

/// plots::write_history_csv of the records.
void write_history_csv(const std::vector<FrameRecord>& records, std::ostream& out);

}  // namespace reorient::trials
