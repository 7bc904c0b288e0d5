#include "reorient/trials/frame_record.hpp"

namespace reorient::trials {

void record_views(FrameRecord& r, const RoomAwarenessd& feature, const Perception<double>& seen,
                  const CameraMount<double>& mount, double head_pitch) {
  plots::record_views(r, feature, seen, mount, head_pitch);
  r.true_camera = camera_view(r.truth, r.head_yaw, head_pitch, mount);
  r.perceived = seen.tiles;
}

}  // namespace reorient::trials
