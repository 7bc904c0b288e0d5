#pragma once
/// @file
/// The recorded stream of a trial: everything the room-awareness feature got, frame by frame, so that
/// the feature can be rerun offline with other parameters (the thesis' offline evaluation, §4.2: record
/// what the robot perceived, replay it through the filter, report the view-direction errors e_mθ of
/// eq. 4.1–4.4). `reorient simulate` writes one (DIR/stream.bin), `reorient replay` reads it
/// (replay.hpp). See docs/trials.md, "Recorded streams and replay".
///
/// Binary layout, version 6. Every integer is little-endian two's complement of the stated width,
/// every real an IEEE-754 binary64 stored as its 64 bit pattern (little-endian), so a value read back is
/// the value written, bit for bit; a bool is one byte, 0 or 1.
///
///     header    8 bytes "REORSTRM", u32 version, u32 histogram bins (kColourBins)
///     group     i32 order n, f64 centre x, f64 centre y, u32 mirror axis count,
///               per axis f64 point x, f64 point y, f64 angle
///     records   each starts with a one-byte tag:
///       'S' segment: a fresh room-awareness instance (the trial has two: training, then trial)
///               params   u64 byte count, the YAML text of the room_awareness section as the parameter
///                        schema writes it (reorient::section_to_yaml; every double in its shortest
///                        exact form, so it reads back bit for bit)
///               combine  u64 byte count, the YAML text of the combine section the evidence was fused with
///               regions  u32 count, per region u32 label length, label bytes, i32 first_column,
///                        i32 columns
///               model    bool training, u64 byte count, the text of BackgroundModel::save
///       'F' frame of the current segment:
///               i32 frame, u8 phase (0 training, 1 trial), f64 time, pose truth (f64 x, y, heading),
///               pose estimate, camera true_camera (f64 centre x, y, z, yaw, elevation),
///               camera motion.previous, camera motion.current,
///               u8 flags (bit 0 train_background, bit 1 reset_confidences after the update (the
///               controller's decision), bit 2 evidence available, bit 3 localization reset before the
///               update, bit 4 fallen, bit 5 penalised),
///               u32 confidence count (= n), f64 fused confidences c_0 … c_{n−1},
///               u32 perceived tile count, per tile i32 tile id and `bins` f64 histogram bins
///       'C' camera (at most one, before any 'L' or 'V'; FrameRecord::camera): the intrinsics f64 fx,
///               fy, ox, oy, u32 width, height; the nominal mount f64 neck_height, forward, up,
///               camera_pitch, camera_yaw, camera_roll; u32 line count, per field line f64 a x, a y,
///               b x, b y (world frame)
///       'L' a training frame's line pixels (FrameRecord::lines): pose the localization held (f64 x,
///               y, heading), f64 head yaw, f64 head pitch (the readings), u32 pixel count, per pixel
///               f64 u, v
///       'V' a training view (FrameRecord::view): pose, f64 head yaw, f64 head pitch, u32 width,
///               u32 height (the camera record's), 2 · width · height bytes of YUYV
///       'E' end: u64 number of frames written. A stream without it is truncated.
///
/// Localization resets. Besides the controller's reset after acting (decision.reset_confidences), the
/// robot resets the confidences when its localization is reset (ReorientingLocalization: a fall calls
/// reset_orientation(), a re-placement reinitialize()), before that frame's update. FrameRecord does not
/// carry that call; run_trial makes it exactly on the first frame of a fall (fallen after a frame that
/// was not) and on the re-entry after a penalty (not penalised after a frame that was), so the writer
/// records bit 3 on those frames.
///
/// The recorded confidences are the FUSED evidence (combine() of RoomAwareness::evidences(): the view
/// confidences and each component's own evidence — what the controller saw); a replay fuses the same way
/// and compares.
///
/// The 'C', 'L' and 'V' records (version 6 on) are what the calibrations of docs/calibration.md read
/// (`reorient calibrate camera|cylinder`); a replay of the room-awareness ignores them.
///
/// Versions. A parameter added to the schema is recorded without a new version. Versions 1–4 stored the
/// parameters field by field, in the order of the RoomAwarenessParams of their day, followed (from
/// version 2) by the f64 combine floor: after the cylinder, model window, filter and confidence fields,
/// f64 min_trained_fraction, f64 landmark_fraction, bool twin_aware_motion, u32 seed; from version 2
/// f64 min_twin_contrast, i32 min_contrast_tiles, f64 contrast_floor; from version 3 f64
/// contrast_evidence_temperature; from version 4 f64 training_outlier_distance, i32
/// training_outlier_min_count. Each switch reads into the component it became (true / > 0 = present:
/// twin_aware_motion, twin_contrast with its gate and evidence, training_guard), a field a version lacks
/// as the behaviour that recorded it (off; version 1: the default combine floor). Writing always uses
/// the current version.
///
/// Reading checks everything before use: magic, version, bin count, enum values, that every real is
/// finite, that every count is within the bounds the data implies (confidences = n, tiles within the
/// cylinder's, labels and model text within fixed limits) and that the data is there — sizes are never
/// trusted for an allocation before the bytes have arrived. A failure throws InputError naming the
/// source, the byte offset and what is wrong.

#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/view_confidence.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/symmetry/symmetry_group.hpp"
#include "reorient/trials/trial.hpp"

namespace reorient::trials {

inline constexpr char kStreamMagic[8] = {'R', 'E', 'O', 'R', 'S', 'T', 'R', 'M'};
inline constexpr std::uint32_t kStreamVersion = 6;
/// The oldest version read_stream still reads.
inline constexpr std::uint32_t kStreamOldestVersion = 1;

/// One frame of a stream: the feature's inputs and what it answered.
struct StreamFrame {
  int frame{0};
  TrialPhase phase{TrialPhase::training};
  double time{0};
  Pose2d truth;
  Pose2d estimate;
  CameraView<double> true_camera{};
  CameraMotion<double> motion{CameraMotion<double>::stationary(CameraView<double>{})};
  bool train_background{false};
  bool reset_confidences{false};  ///< after the update (the controller acted on the confidences)
  bool localization_reset{false};  ///< before the update (a fall began or a penalised robot came back)
  bool fallen{false};
  bool penalised{false};
  /// The fused evidence as recorded (the reference of a bit-for-bit replay).
  std::vector<double> confidence;
  bool evidence_available{false};
  PerceivedTiles<double> perceived;

  /// Who vouched for the pose the frame was learnt at: the caller in the training phase (the trial
  /// told the robot its pose), the behaviour in the trial.
  PoseTrust trust() const {
    if (!train_background) return PoseTrust::none;
    return phase == TrialPhase::training ? PoseTrust::caller : PoseTrust::behaviour;
  }
};

/// One room-awareness instance: how it was built and the frames it saw.
struct StreamSegment {
  RoomAwarenessParams<double> params;
  /// How the recorded confidences were fused (version 1: the defaults, all it could have used).
  CombineParams<double> combine;
  std::vector<ViewRegion> regions;
  BackgroundModel<double> model{1, 1};
  std::vector<StreamFrame> frames;
};

struct Stream {
  SymmetryGroupd group;
  std::vector<StreamSegment> segments;
  /// The camera the line pixels and views were seen with (absent: the run recorded neither).
  std::optional<RecordedCamera> camera;
  /// The training's line pixels and views, in the order recorded.
  std::vector<calibration::LineObservationFrame> lines;
  std::vector<calibration::ViewFrame> views;

  std::size_t frames() const;
};

/// Writes a stream as frames arrive (e.g. from a TrialObserver). The header and the group are written
/// with the first segment (the group is the feature's), the end record by finish() (or the destructor,
/// if finish() was not called and no exception is unwinding); a stream without its end record reads as
/// truncated.
class StreamWriter {
 public:
  /// `combine`: the CombineParams the recorded run fuses its evidence with (run_trial: the scenario's
  /// robot configuration's, else the defaults); FrameRecord does not carry them.
  explicit StreamWriter(std::ostream& out, const CombineParams<double>& combine = {});
  ~StreamWriter();
  StreamWriter(const StreamWriter&) = delete;
  StreamWriter& operator=(const StreamWriter&) = delete;

  /// Starts a segment from a copy of a feature that has not seen a frame yet (FrameRecord::feature_start).
  /// InvalidArgument if its group differs from the first segment's.
  void begin_segment(const RoomAwarenessd& fresh);
  /// Appends one frame to the current segment (InvalidArgument before the first segment, or if the
  /// record's confidences are not one per twin).
  void frame(const FrameRecord& r);
  /// Convenience for a TrialObserver: begin_segment when the record carries feature_start, then frame,
  /// then the record's camera, line pixels and view.
  void record(const FrameRecord& r);
  /// The camera record; InvalidArgument before the first segment or when one was written already.
  void camera(const RecordedCamera& c);
  /// A training frame's line pixels; InvalidArgument before the camera record.
  void lines(const calibration::LineObservationFrame& f);
  /// A training view; InvalidArgument before the camera record or when its size is not the camera's.
  void view(const calibration::ViewFrame& v);
  /// Writes the end record and flushes; InvalidArgument when no segment was begun, InputError if the
  /// output failed. Idempotent.
  void finish();

  std::uint64_t frames() const { return frames_; }
  std::uint64_t segments() const { return segments_; }

 private:
  std::ostream& out_;
  CombineParams<double> combine_;
  SymmetryGroupd group_;
  std::uint64_t frames_{0};
  std::uint64_t segments_{0};
  bool finished_{false};
  std::optional<RecordedCamera> camera_;
  bool last_fallen_{false}, last_penalised_{false};  ///< the previous frame's, for localization_reset
};

/// Reads a whole stream; InputError naming `source`, the byte offset and the problem on any defect.
Stream read_stream(std::istream& in, const std::string& source);

/// Writes a whole stream (the inverse of read_stream; used to re-encode or to build test streams).
void write_stream(std::ostream& out, const Stream& stream);

}  // namespace reorient::trials
