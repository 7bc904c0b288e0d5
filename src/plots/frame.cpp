// Filling a plotted frame from a ReorientingLocalization cycle and its room-awareness.
#include "reorient/plots/frame.hpp"

#include <algorithm>

#include "reorient/geometry/angle.hpp"

namespace reorient::plots {

void record_cycle(Frame& r, const LocalizationCycle<double>& c) {
  r.estimate = c.estimate.pose;
  r.confidence = c.fused.confidence;
  r.evidence_available = c.fused.available;
  r.decision = c.decision;
  r.decision.train_background = c.trained;  // what this frame trained with
}

void record_views(Frame& r, const RoomAwarenessd& feature, const Perception<double>& seen,
                  const CameraMount<double>& mount, double head_pitch) {
  const SymmetryGroupd& g = feature.group();
  const Cylinder<double>& cyl = feature.cylinder();
  r.view_particles = feature.filter().particles();
  r.expected_views.clear();
  if (const auto v = expected_view_point(cyl, camera_view(r.estimate, r.head_yaw, head_pitch, mount)))
    for (int m = 0; m < g.order(); ++m)
      r.expected_views.push_back(WallPoint<double>{wrap_angle(v->theta + g.angle(m)), v->z});
  r.true_view = expected_view_point(cyl, camera_view(r.truth, r.head_yaw, head_pitch, mount));
  r.confidence_window = std::min(feature.params().confidence.window, pi_v<double> / g.order());
  r.perceived_tiles.clear();
  for (const auto& t : seen.tiles) r.perceived_tiles.push_back(t.first);
}

Frame history_entry(const Frame& r) {
  Frame light;
  light.frame = r.frame;
  light.phase = r.phase;
  light.time = r.time;
  light.head_yaw = r.head_yaw;
  light.truth = r.truth;
  light.estimate = r.estimate;
  light.confidence = r.confidence;
  light.evidence_available = r.evidence_available;
  light.decision = r.decision;
  return light;
}

}  // namespace reorient::plots
