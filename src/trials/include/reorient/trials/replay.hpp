#pragma once
/// @file
/// replay(): reruns the room-awareness feature offline on a recorded stream (stream.hpp), as the thesis
/// evaluates its filter configurations (§4.2): the same perceived histograms, camera motion, estimates
/// and training flags, with the recorded or other parameters, scored by the view-direction error e_mθ
/// (eq. 4.1–4.2: the unweighted circular mean of the view particles' polar angles against the polar
/// angle at which the true camera's optical axis meets the wall), the error along the wall e_m
/// (eq. 4.3) and the particles' angular variance (eq. 4.4, as a mean).
///
/// Per segment: RoomAwarenessd(group, params, recorded regions), set_model(recorded model), then per
/// frame reset_confidences() if the localization was reset before it (a fall, a re-placement), then
/// update(perceived, motion, estimate, train_background), the fused evidence combine(evidences()) is
/// compared with the recorded one (the recorded CombineParams; evidences() holds each component's own
/// evidence too, as ReorientingLocalization fuses), e_mθ is taken after the update, and reset_confidences() follows when
/// the recorded decision asked for it — the order run_trial uses.
///
/// Parameters. Without an override each segment uses its recorded params, so the replay must reproduce
/// the recorded confidences bit for bit (the feature is deterministic given its inputs and its seed).
/// With an override, every segment uses the override's params except:
///  * the cylinder must equal the recorded one field by field (the perceived tile ids and the model
///    are tied to it): InvalidArgument naming the first field that differs otherwise;
///  * the seed stays each segment's recorded one (the two segments of a trial have different seeds, one
///    override value cannot stand for both), unless SeedPolicy::from_override is passed;
///  * the background model is the recorded one, so its window N is the recorded model's; an override's
///    different model_window has no effect and is reported in ReplayResult::notes.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/trials/stream.hpp"

namespace reorient::trials {

enum class SeedPolicy {
  recorded,       ///< each segment keeps the seed it was recorded with
  from_override,  ///< every segment uses the override's seed
};

/// Summary of an error series: count, mean, RMS and max (ErrorSeries, evaluation.hpp), median and p90
/// (Summary::of, batch.hpp: nearest-rank p90, the median of an even count the mean of the middle two).
struct ErrorStats {
  std::size_t count{0};
  double mean{0}, rms{0}, max{0}, median{0}, p90{0};
};

/// The replayed answer of one frame.
struct ReplayFrame {
  int frame{0};
  TrialPhase phase{TrialPhase::training};
  double time{0};
  std::vector<double> confidence;  ///< fused, as the controller would have seen it
  bool evidence_available{false};
  /// Equal to the recorded fused confidences and availability (operator== on each double).
  bool identical{false};
  /// e_mθ (eq. 4.2) [rad], absent when the particles' mean view point is undefined or the true camera
  /// is outside the cylinder.
  std::optional<double> view_error;
  std::optional<double> wall_error;  ///< e_m (eq. 4.3) [m], when view_error is defined
  double angular_variance{0};        ///< eq. 4.4 as a mean over the particles [rad²], 0 when undefined
  std::size_t perceived_tiles{0};    ///< tiles the frame's image gave a histogram for
  /// The localization's recorded estimate against the truth: distance [m] and |heading difference|
  /// [rad], as recorded (in the trial phase an estimate on a twin counts as that far off).
  double position_error{0}, heading_error{0};
};

struct ReplaySegment {
  RoomAwarenessParams<double> params;  ///< as replayed (override applied)
  TrialPhase phase{TrialPhase::training};  ///< the phase of the segment's first frame
  std::size_t frames{0};
  std::size_t differing_frames{0};
  ErrorStats view_error;  ///< e_mθ [rad]
  ErrorStats wall_error;  ///< e_m [m]
  /// Seconds from the segment's first frame to the first of kConvergedFrames frames in a row with e_mθ
  /// within kConvergedViewError (how fast the view filter finds the view, Fig. 4.15); absent when it
  /// never does. Frames in a row, because the circular mean of a spread cloud may pass the view by chance.
  std::optional<double> converged_s;
};

/// A segment has converged when e_mθ stays within a third of the SPL cylinder's 13.8° tile columns for
/// a second at 10 Hz.
inline constexpr double kConvergedViewError = 0.08;  // rad, 4.6°
inline constexpr int kConvergedFrames = 10;

/// A training frame whose estimate is farther than this from the truth is "off" (ReplayResult).
constexpr double kPoseOffDistance = 0.15;               // m
constexpr double kPoseOffHeading = 5 * pi_v<double> / 180;  // rad

struct ReplayResult {
  std::vector<ReplayFrame> frames;
  std::vector<ReplaySegment> segments;
  /// Every frame's fused confidences (and availability) equal the recorded ones exactly.
  bool bit_identical{false};
  std::size_t differing_frames{0};
  ErrorStats view_error;        ///< e_mθ over all frames [rad]
  ErrorStats trial_view_error;  ///< e_mθ over the trial phase's frames [rad]
  ErrorStats wall_error;        ///< e_m over all frames [m]
  ErrorStats angular_variance;  ///< eq. 4.4 over the frames with a defined e_mθ [rad²]
  /// The localization's estimate over the training frames (where the pose is trusted and the background
  /// learnt): distance to the truth [m], |heading difference| [rad], and the frames off by more than
  /// kPoseOffDistance or kPoseOffHeading.
  ErrorStats training_position_error, training_heading_error;
  std::size_t training_frames_off{0};
  /// Override fields that could not apply (see the file comment).
  std::vector<std::string> notes;
  double seconds{0};  ///< wall-clock time of the replay loop
};

/// What the view filter is measured by in a replay: the recorded images' histograms against the
/// background model, or the artificial ideal measurement from the true camera (thesis eq. 3.24,
/// eq. 4.5–4.7), which needs the ground truth the stream holds — or nothing: the particles only move
/// (the motion models compared on their own, Fig. 4.7).
enum class Measurement { recorded, ideal, none };

/// How a replay departs from the recording, for the filter experiments of thesis §4.2.
struct ReplayMode {
  Measurement measurement{Measurement::recorded};
  /// σ of the ideal measurement along the wall [m]; 0: one tile width (2πr / columns), as the thesis.
  double ideal_sigma_m{0};
  /// Every segment's view particles start on the true view point of its first frame (Fig. 4.7's setup).
  bool init_true_view{false};
  /// The number of view particles instead of the parameters' (>= 1).
  std::optional<int> particles;
  /// Applied to each segment's parameters (the override's, or the recorded ones) before they are used,
  /// e.g. settings of one key (`reorient replay --set`); the cylinder must stay the recorded one.
  std::function<RoomAwarenessParams<double>(const RoomAwarenessParams<double>&)> adjust;
};

/// Replays `stream` (see the file comment) as `mode` says. With the ideal measurement or none only the
/// view filter runs (RoomAwareness::update_view_only): the confidences stay at their reset values. InvalidArgument for an override that is invalid or whose
/// cylinder differs from the recorded one, or a bad mode; InputError naming the frame for a recorded
/// input the feature rejects.
ReplayResult replay(const Stream& stream, const std::optional<RoomAwarenessParams<double>>& override,
                    SeedPolicy seeds = SeedPolicy::recorded, const ReplayMode& mode = {});

/// The room-awareness' parameters for segment `index` of a rerun.
using SegmentParams = std::function<RoomAwarenessParams<double>(std::size_t index, const StreamSegment&)>;
/// Called once per segment with its fresh feature, before its first frame.
using SegmentStart = std::function<void(std::size_t index, const RoomAwarenessd&)>;
/// Called for every frame after the feature's update and before the recorded controller reset.
using FrameRerun = std::function<void(std::size_t segment, const StreamFrame&, const RoomAwarenessd&)>;

/// Feeds every segment's recorded inputs to a fresh RoomAwarenessd (the stream's group, params_of's
/// parameters, the recorded regions and background model) in the order run_trial used — see the file
/// comment — calling `on_frame` after each update. `on_segment` may be empty. What replay() and the
/// confidence calibration both rerun. An InvalidArgument from the feature or a callback becomes an
/// InputError "`who`: segment S, frame F: the recorded input is rejected: …".
/// Instead of the feature's update: what one frame does to it (e.g. RoomAwareness::update_view_only).
using FrameStep = std::function<void(const StreamFrame&, RoomAwarenessd&)>;
void rerun_room_awareness(const Stream& stream, const std::string& who, const SegmentParams& params_of,
                          const SegmentStart& on_segment, const FrameRerun& on_frame, const FrameStep& step = {});

/// ErrorStats of `values` (all zero when empty).
ErrorStats error_stats(std::vector<double> values);

}  // namespace reorient::trials
