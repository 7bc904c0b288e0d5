#include "reorient/trials/plots.hpp"

namespace reorient::trials {

namespace {

std::vector<plots::Frame> frames_of(const std::vector<FrameRecord>& records) {
  return std::vector<plots::Frame>(records.begin(), records.end());
}

}  // namespace

cv::Mat plot_confidence_history(const std::vector<FrameRecord>& records, const std::string& title) {
  return plots::plot_confidence_history(frames_of(records), title);
}

cv::Mat plot_field(const TrialWorld& world, const FrameRecord& r) {
  if (!world.world.arena_geometry) return plots::plot_field(world.world.field, r);
  return plots::plot_arena(*world.world.arena_geometry, world.landmarks.get(), world.group.center(), r);
}

void write_history_csv(const std::vector<FrameRecord>& records, std::ostream& out) {
  plots::write_history_csv(frames_of(records), out);
}

}  // namespace reorient::trials
