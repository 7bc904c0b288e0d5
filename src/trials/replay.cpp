// Offline rerun of the room-awareness on a recorded stream, scored by the view-direction errors of
// thesis §4.2.1 (eq. 4.1–4.4). See replay.hpp for what is replayed and how an override applies.
#include "reorient/trials/replay.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/evaluation.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/trials/batch.hpp"

namespace reorient::trials {

namespace {

/// The recorded tile ids and histograms, and the model, belong to one tiling of the wall: replaying
/// them on another cylinder would compare unrelated tiles. Every field must match exactly.
void check_same_cylinder(const CylinderParams<double>& recorded, const CylinderParams<double>& given,
                         std::size_t segment) {
  const auto mismatch = [&](const char* field, double rec, double giv) {
    throw InvalidArgument(detail::concat("replay: the override's cylinder ", field, " is ", giv,
                                         ", segment ", segment, " was recorded with ", rec,
                                         "; the perceived tiles and the model belong to the recorded cylinder"));
  };
  if (given.radius != recorded.radius) mismatch("radius", recorded.radius, given.radius);
  if (given.rows != recorded.rows) mismatch("rows", recorded.rows, given.rows);
  if (given.columns != recorded.columns) mismatch("columns", recorded.columns, given.columns);
  if (given.z_min != recorded.z_min) mismatch("z_min", recorded.z_min, given.z_min);
  if (given.z_max != recorded.z_max) mismatch("z_max", recorded.z_max, given.z_max);
  if (given.first_column_angle != recorded.first_column_angle)
    mismatch("first_column_angle", recorded.first_column_angle, given.first_column_angle);
  if (given.center.x() != recorded.center.x()) mismatch("center x", recorded.center.x(), given.center.x());
  if (given.center.y() != recorded.center.y()) mismatch("center y", recorded.center.y(), given.center.y());
  if (given.wall_offset.x() != recorded.wall_offset.x())
    mismatch("wall_offset x", recorded.wall_offset.x(), given.wall_offset.x());
  if (given.wall_offset.y() != recorded.wall_offset.y())
    mismatch("wall_offset y", recorded.wall_offset.y(), given.wall_offset.y());
}

}  // namespace

ErrorStats error_stats(std::vector<double> values) {
  ErrorStats s;
  ErrorSeries<double> series;
  for (double v : values) series.add(v);
  s.count = series.count();
  s.mean = series.mean();
  s.rms = series.rms();
  s.max = series.max();
  const Summary q = Summary::of(std::move(values));
  s.median = q.median.value_or(0.0);
  s.p90 = q.p90.value_or(0.0);
  return s;
}

void rerun_room_awareness(const Stream& stream, const std::string& who, const SegmentParams& params_of,
                          const SegmentStart& on_segment, const FrameRerun& on_frame, const FrameStep& step) {
  for (std::size_t si = 0; si < stream.segments.size(); ++si) {
    const StreamSegment& seg = stream.segments[si];
    RoomAwarenessd feature(stream.group, params_of(si, seg), seg.regions);
    feature.set_model(seg.model);
    if (on_segment) on_segment(si, feature);
    for (const StreamFrame& f : seg.frames) {
      try {
        if (f.localization_reset) feature.reset_confidences();
        if (step) step(f, feature);
        else feature.update(f.perceived, f.motion, f.estimate, f.trust());
        on_frame(si, f, feature);
        if (f.reset_confidences) feature.reset_confidences();
      } catch (const InvalidArgument& e) {
        throw InputError(detail::concat(who, ": segment ", si, ", frame ", f.frame,
                                        ": the recorded input is rejected: ", e.what()));
      }
    }
  }
}

ReplayResult replay(const Stream& stream, const std::optional<RoomAwarenessParams<double>>& override,
                    SeedPolicy seeds, const ReplayMode& mode) {
  if (override) override->validate();
  REORIENT_CHECK(!mode.particles || *mode.particles >= 1, "replay: particles must be >= 1, got ",
                 mode.particles.value_or(0));
  REORIENT_CHECK(std::isfinite(mode.ideal_sigma_m) && mode.ideal_sigma_m >= 0,
                 "replay: ideal_sigma_m must be >= 0 (0: one tile width), got ", mode.ideal_sigma_m);
  ReplayResult out;
  out.frames.reserve(stream.frames());
  std::vector<double> all_view, trial_view, all_wall, all_variance, training_position, training_heading;
  std::vector<std::vector<double>> seg_view(stream.segments.size()), seg_wall(stream.segments.size());
  // Per segment: the start time and length of the current run of converged frames.
  std::vector<std::optional<std::pair<double, int>>> run_start(stream.segments.size());
  const auto start = std::chrono::steady_clock::now();

  const auto params_of = [&](std::size_t si, const StreamSegment& seg) {
    RoomAwarenessParams<double> params = seg.params;
    if (override) {
      check_same_cylinder(seg.params.cylinder, override->cylinder, si);
      params = *override;
      if (seeds == SeedPolicy::recorded) params.seed = seg.params.seed;
      if (override->model_window != seg.model.window())
        out.notes.push_back(detail::concat("segment ", si, ": model_window ", override->model_window,
                                           " of the override does not apply, the recorded background model has "
                                           "window ",
                                           seg.model.window()));
    }
    if (mode.adjust) {
      const std::uint32_t seed = params.seed;
      params = mode.adjust(params);
      check_same_cylinder(seg.params.cylinder, params.cylinder, si);
      params.seed = seed;
    }
    if (mode.particles) params.filter.particles = *mode.particles;
    if (mode.init_true_view && !seg.frames.empty()) {
      const Cylinder<double> cylinder(params.cylinder);
      if (const auto truth = expected_view_point(cylinder, seg.frames.front().true_camera)) {
        params.filter.initialization = ViewInitialization::given;
        params.filter.initial_theta = truth->theta;
        params.filter.initial_z = truth->z;
      }
    }
    return params;
  };
  // The ideal measurement from the true camera, σ one tile width unless given.
  std::vector<double> table;
  const auto ideal_step = [&](const StreamFrame& f, RoomAwarenessd& feature) {
    const Cylinder<double>& cylinder = feature.cylinder();
    const double sigma = mode.ideal_sigma_m > 0
                             ? mode.ideal_sigma_m
                             : 2 * pi_v<double> * cylinder.radius() / cylinder.params().columns;
    const auto truth = expected_view_point(cylinder, f.true_camera);
    if (truth) ideal_distances(cylinder, *truth, sigma, table);
    feature.update_view_only(f.motion, truth ? &table : nullptr);
  };
  const auto motion_step = [](const StreamFrame& f, RoomAwarenessd& feature) { feature.update_view_only(f.motion, nullptr); };
  const auto on_segment = [&](std::size_t si, const RoomAwarenessd& feature) {
    const StreamSegment& seg = stream.segments[si];
    ReplaySegment rs;
    rs.params = feature.params();
    rs.phase = seg.frames.empty() ? TrialPhase::training : seg.frames.front().phase;
    rs.frames = seg.frames.size();
    out.segments.push_back(std::move(rs));
  };
  const auto on_frame = [&](std::size_t si, const StreamFrame& f, const RoomAwarenessd& feature) {
    const StreamSegment& seg = stream.segments[si];
    const Cylinder<double>& cyl = feature.cylinder();
    ReplayFrame rf;
    rf.frame = f.frame;
    rf.phase = f.phase;
    rf.time = f.time;
    rf.perceived_tiles = f.perceived.size();
    rf.position_error = (f.estimate.translation() - f.truth.translation()).norm();
    rf.heading_error = std::abs(angle_diff(f.estimate.heading(), f.truth.heading()));
    if (f.phase == TrialPhase::training) {
      training_position.push_back(rf.position_error);
      training_heading.push_back(rf.heading_error);
      if (rf.position_error > kPoseOffDistance || rf.heading_error > kPoseOffHeading) ++out.training_frames_off;
    }
    // The controller saw the fused evidence; fusing the one feature's raw evidence the same way gives
    // the values the stream recorded.
    const SymmetryEvidence<double> fused = combine(feature.evidences(), seg.combine);
    rf.confidence = fused.confidence;
    rf.evidence_available = fused.available;
    // Eq. 4.1: the particles' unweighted mean view point, after this frame's update (where
    // FrameRecord::view_particles are taken); eq. 4.2–4.4 against the true camera's view point.
    const auto& particles = feature.filter().particles();
    const MeanViewPoint<double> mean = mean_view_point(cyl, particles);
    const auto truth = expected_view_point(cyl, f.true_camera);
    if (mean.defined) rf.angular_variance = angular_variance(particles, mean.theta);
    if (mean.defined && truth) {
      rf.view_error = view_angle_error(truth->theta, mean.theta);
      rf.wall_error = view_wall_error(cyl, *truth, WallPoint<double>{mean.theta, mean.z});
    }
    rf.identical = rf.confidence == f.confidence && rf.evidence_available == f.evidence_available;
    if (!rf.identical) ++out.segments[si].differing_frames;
    if (rf.view_error) {
      seg_view[si].push_back(*rf.view_error);
      if (*rf.view_error > kConvergedViewError) {
        run_start[si].reset();
      } else {
        if (!run_start[si]) run_start[si] = std::make_pair(f.time - seg.frames.front().time, 0);
        if (++run_start[si]->second == kConvergedFrames && !out.segments[si].converged_s)
          out.segments[si].converged_s = run_start[si]->first;
      }
      all_view.push_back(*rf.view_error);
      if (f.phase == TrialPhase::trial) trial_view.push_back(*rf.view_error);
      seg_wall[si].push_back(*rf.wall_error);
      all_wall.push_back(*rf.wall_error);
      all_variance.push_back(rf.angular_variance);
    }
    out.frames.push_back(std::move(rf));
  };
  const FrameStep step = mode.measurement == Measurement::ideal  ? FrameStep(ideal_step)
                         : mode.measurement == Measurement::none ? FrameStep(motion_step)
                                                                 : FrameStep();
  rerun_room_awareness(stream, "replay", params_of, on_segment, on_frame, step);

  for (std::size_t si = 0; si < out.segments.size(); ++si) {
    ReplaySegment& rs = out.segments[si];
    rs.view_error = error_stats(std::move(seg_view[si]));
    rs.wall_error = error_stats(std::move(seg_wall[si]));
    out.differing_frames += rs.differing_frames;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.bit_identical = out.differing_frames == 0;
  out.view_error = error_stats(std::move(all_view));
  out.trial_view_error = error_stats(std::move(trial_view));
  out.wall_error = error_stats(std::move(all_wall));
  out.angular_variance = error_stats(std::move(all_variance));
  out.training_position_error = error_stats(std::move(training_position));
  out.training_heading_error = error_stats(std::move(training_heading));
  return out;
}

}  // namespace reorient::trials
