// The recorded stream of a trial (layout in stream.hpp): what the room-awareness got each frame, for
// the offline reruns of thesis §4.2.
#include "reorient/trials/stream.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "reorient/config/robot_config.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_aware_motion.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"

namespace reorient::trials {

namespace {

// Fixed limits of a stream, far above anything a trial produces, so that a corrupted count is caught
// before it drives a loop or an allocation.
constexpr std::uint32_t kMaxOrder = 1024;
constexpr std::uint32_t kMaxMirrorAxes = 2 * kMaxOrder;
constexpr std::uint32_t kMaxRegions = 4096;
constexpr std::uint32_t kMaxLabel = 4096;
constexpr std::uint64_t kMaxModelBytes = std::uint64_t(1) << 30;
constexpr std::uint64_t kMaxSectionBytes = std::uint64_t(1) << 20;

constexpr char kSegmentTag = 'S';
constexpr char kFrameTag = 'F';
constexpr char kEndTag = 'E';
constexpr char kCameraTag = 'C';
constexpr char kLinesTag = 'L';
constexpr char kViewTag = 'V';
constexpr std::uint32_t kMaxFieldLines = 4096;
constexpr std::uint32_t kMaxLinePixels = std::uint32_t(1) << 22;
constexpr int kMaxImageSide = 1 << 14;

// ---- writing ---------------------------------------------------------------------------------------

/// Little-endian bytes of an unsigned integer, independent of the host's byte order.
template <class U>
void put_uint(std::ostream& out, U v) {
  char b[sizeof(U)];
  for (std::size_t i = 0; i < sizeof(U); ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xff);
  out.write(b, sizeof(U));
}

void put_u8(std::ostream& out, std::uint8_t v) { put_uint(out, v); }
void put_u32(std::ostream& out, std::uint32_t v) { put_uint(out, v); }
void put_u64(std::ostream& out, std::uint64_t v) { put_uint(out, v); }
void put_i32(std::ostream& out, int v) { put_u32(out, static_cast<std::uint32_t>(static_cast<std::int32_t>(v))); }
void put_bool(std::ostream& out, bool v) { put_u8(out, v ? 1 : 0); }

/// The bit pattern of a double: the value read back is identical, NaN payloads and −0 included.
void put_f64(std::ostream& out, double v) {
  static_assert(sizeof(double) == sizeof(std::uint64_t), "binary64 doubles are required");
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  put_u64(out, bits);
}

void put_pose(std::ostream& out, const Pose2d& p) {
  put_f64(out, p.x());
  put_f64(out, p.y());
  put_f64(out, p.heading());
}

void put_camera(std::ostream& out, const CameraView<double>& c) {
  put_f64(out, c.center.x());
  put_f64(out, c.center.y());
  put_f64(out, c.center.z());
  put_f64(out, c.yaw);
  put_f64(out, c.elevation);
}

/// u64 byte count, then the text: a section's parameters as the schema writes them (parameter_schema.hpp,
/// whose exact YAML round trip the configuration tests check), or the background model's own format.
void put_text(std::ostream& out, const std::string& text) {
  put_u64(out, text.size());
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void put_segment_header(std::ostream& out, const RoomAwarenessParams<double>& params,
                        const CombineParams<double>& combine, const std::vector<ViewRegion>& regions,
                        const BackgroundModel<double>& model) {
  put_u8(out, static_cast<std::uint8_t>(kSegmentTag));
  put_text(out, section_to_yaml(params));
  put_text(out, section_to_yaml(combine));
  put_u32(out, static_cast<std::uint32_t>(regions.size()));
  for (const ViewRegion& r : regions) {
    put_u32(out, static_cast<std::uint32_t>(r.label.size()));
    out.write(r.label.data(), static_cast<std::streamsize>(r.label.size()));
    put_i32(out, r.first_column);
    put_i32(out, r.columns);
  }
  // The model's own versioned text format is exact (max_digits10) and keeps one source of truth for
  // its layout; its training flag is not part of that format, so it goes first.
  std::ostringstream text;
  model.save(text);
  put_bool(out, model.training());
  put_text(out, text.str());
}

void put_frame(std::ostream& out, const StreamFrame& f) {
  put_u8(out, static_cast<std::uint8_t>(kFrameTag));
  put_i32(out, f.frame);
  put_u8(out, f.phase == TrialPhase::trial ? 1 : 0);
  put_f64(out, f.time);
  put_pose(out, f.truth);
  put_pose(out, f.estimate);
  put_camera(out, f.true_camera);
  put_camera(out, f.motion.previous);
  put_camera(out, f.motion.current);
  put_u8(out, static_cast<std::uint8_t>((f.train_background ? 1 : 0) | (f.reset_confidences ? 2 : 0) |
                                        (f.evidence_available ? 4 : 0) | (f.localization_reset ? 8 : 0) |
                                        (f.fallen ? 16 : 0) | (f.penalised ? 32 : 0)));
  put_u32(out, static_cast<std::uint32_t>(f.confidence.size()));
  for (double c : f.confidence) put_f64(out, c);
  put_u32(out, static_cast<std::uint32_t>(f.perceived.size()));
  for (const auto& [tile, h] : f.perceived) {
    put_i32(out, tile);
    for (int b = 0; b < kColourBins; ++b) put_f64(out, h[b]);
  }
}

void put_recorded_camera(std::ostream& out, const RecordedCamera& c) {
  put_u8(out, static_cast<std::uint8_t>(kCameraTag));
  put_f64(out, c.camera.fx());
  put_f64(out, c.camera.fy());
  put_f64(out, c.camera.ox());
  put_f64(out, c.camera.oy());
  put_u32(out, static_cast<std::uint32_t>(c.camera.width()));
  put_u32(out, static_cast<std::uint32_t>(c.camera.height()));
  const CameraMount<double>& m = c.mount;
  for (double v : {m.neck_height, m.forward, m.up, m.camera_pitch, m.camera_yaw, m.camera_roll}) put_f64(out, v);
  put_u32(out, static_cast<std::uint32_t>(c.lines.size()));
  for (const LineSegment<double>& l : c.lines)
    for (double v : {l.a.x(), l.a.y(), l.b.x(), l.b.y()}) put_f64(out, v);
}

void put_lines(std::ostream& out, const calibration::LineObservationFrame& f) {
  put_u8(out, static_cast<std::uint8_t>(kLinesTag));
  put_pose(out, f.pose);
  put_f64(out, f.head_yaw);
  put_f64(out, f.head_pitch);
  put_u32(out, static_cast<std::uint32_t>(f.pixels.size()));
  for (const Eigen::Vector2d& p : f.pixels) {
    put_f64(out, p.x());
    put_f64(out, p.y());
  }
}

void put_view(std::ostream& out, const calibration::ViewFrame& v) {
  put_u8(out, static_cast<std::uint8_t>(kViewTag));
  put_pose(out, v.pose);
  put_f64(out, v.head_yaw);
  put_f64(out, v.head_pitch);
  put_u32(out, static_cast<std::uint32_t>(v.width));
  put_u32(out, static_cast<std::uint32_t>(v.height));
  out.write(reinterpret_cast<const char*>(v.yuyv.data()), static_cast<std::streamsize>(v.yuyv.size()));
}

void put_header(std::ostream& out, const SymmetryGroupd& g) {
  out.write(kStreamMagic, sizeof kStreamMagic);
  put_u32(out, kStreamVersion);
  put_u32(out, static_cast<std::uint32_t>(kColourBins));
  put_i32(out, g.order());
  put_f64(out, g.center().x());
  put_f64(out, g.center().y());
  put_u32(out, static_cast<std::uint32_t>(g.mirror_axes().size()));
  for (const auto& a : g.mirror_axes()) {
    put_f64(out, a.point.x());
    put_f64(out, a.point.y());
    put_f64(out, a.angle);
  }
}

// ---- reading ---------------------------------------------------------------------------------------

/// Reads with its own byte count (tellg is not available on every stream) and turns every defect into
/// an InputError naming the source and the offset of the field that is wrong.
class Reader {
 public:
  Reader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const {
    throw InputError(detail::concat(source_, ": byte ", at, ": ", what));
  }

  std::uint64_t offset() const { return offset_; }

  void bytes(char* dst, std::size_t n, const char* what) {
    const std::uint64_t at = offset_;
    in_.read(dst, static_cast<std::streamsize>(n));
    const auto got = static_cast<std::size_t>(in_.gcount());
    offset_ += got;
    if (got != n) fail(at, detail::concat("truncated: ", what, " needs ", n, " bytes, ", got, " left"));
  }

  template <class U>
  U uint(const char* what) {
    unsigned char b[sizeof(U)];
    bytes(reinterpret_cast<char*>(b), sizeof(U), what);
    U v = 0;
    for (std::size_t i = 0; i < sizeof(U); ++i) v = static_cast<U>(v | (static_cast<U>(b[i]) << (8 * i)));
    return v;
  }

  std::uint8_t u8(const char* what) { return uint<std::uint8_t>(what); }
  std::uint32_t u32(const char* what) { return uint<std::uint32_t>(what); }
  std::uint64_t u64(const char* what) { return uint<std::uint64_t>(what); }
  int i32(const char* what) { return static_cast<int>(static_cast<std::int32_t>(u32(what))); }

  bool boolean(const char* what) {
    const std::uint64_t at = offset_;
    const std::uint8_t v = u8(what);
    if (v > 1) fail(at, detail::concat(what, " must be 0 or 1, got ", int(v)));
    return v == 1;
  }

  /// A finite binary64 (no field of a stream may be NaN or infinite).
  double f64(const char* what) {
    const std::uint64_t at = offset_;
    const std::uint64_t bits = u64(what);
    double v = 0;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) fail(at, detail::concat(what, " is not finite (", v, ")"));
    return v;
  }

  /// An int in [lo, hi].
  int int_in(const char* what, int lo, int hi) {
    const std::uint64_t at = offset_;
    const int v = i32(what);
    if (v < lo || v > hi) fail(at, detail::concat(what, " ", v, " outside [", lo, ", ", hi, "]"));
    return v;
  }

  /// A count in [0, max].
  std::uint32_t count(const char* what, std::uint32_t max) {
    const std::uint64_t at = offset_;
    const std::uint32_t v = u32(what);
    if (v > max) fail(at, detail::concat(what, " ", v, " exceeds the limit ", max));
    return v;
  }

  /// An enum stored as one byte, its index in EnumNames<E> (enum_names.hpp).
  template <class E>
  E enumeration(const char* what) {
    const std::uint64_t at = offset_;
    const std::uint8_t v = u8(what);
    const std::optional<E> e = enum_from_index<E>(v);
    if (!e) fail(at, detail::concat(what, ": unknown value ", int(v), " (", enum_name_list<E>(), ")"));
    return *e;
  }

  /// `n` bytes of text, read in chunks so that the memory used follows the bytes that really arrive.
  std::string text(std::uint64_t n, const char* what) {
    std::string s;
    char chunk[65536];
    while (s.size() < n) {
      const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(sizeof chunk, n - s.size()));
      bytes(chunk, k, what);
      s.append(chunk, k);
    }
    return s;
  }

  /// A u64 byte count ("<what> byte count", at most `limit`), then that many bytes of text (`text_what`).
  std::string counted_text(const std::string& what, const char* text_what, std::uint64_t limit) {
    const std::uint64_t at = offset_;
    const std::string count_what = what + " byte count";
    const std::uint64_t n = u64(count_what.c_str());
    if (n > limit) fail(at, detail::concat(count_what, " ", n, " exceeds the limit ", limit));
    return text(n, text_what);
  }

  /// True at a clean end of the input (nothing more to read).
  bool at_end() { return in_.peek() == std::char_traits<char>::eof(); }

  const std::string& source() const { return source_; }

 private:
  std::istream& in_;
  std::string source_;
  std::uint64_t offset_{0};
};

Pose2d read_pose(Reader& r, const char* what) {
  const double x = r.f64(what), y = r.f64(what), heading = r.f64(what);
  return Pose2d(x, y, heading);
}

CameraView<double> read_camera(Reader& r, const char* what) {
  const std::uint64_t at = r.offset();
  CameraView<double> c;
  c.center.x() = r.f64(what);
  c.center.y() = r.f64(what);
  c.center.z() = r.f64(what);
  c.yaw = r.f64(what);
  c.elevation = r.f64(what);
  if (!(std::abs(c.elevation) < pi_v<double> / 2))
    r.fail(at, detail::concat(what, ": elevation ", c.elevation, " outside (-pi/2, pi/2)"));
  return c;
}

/// Versions 1–4 stored the room-awareness parameters field by field, its additions as switches (0 or
/// false = off); each is read into the component it became, so the same instance is rebuilt.
RoomAwarenessParams<double> read_legacy_params(Reader& r, std::uint32_t version) {
  const std::uint64_t at = r.offset();
  RoomAwarenessParams<double> p;
  p.cylinder.radius = r.f64("cylinder radius");
  p.cylinder.rows = r.int_in("cylinder rows", 1, 64);
  p.cylinder.columns = r.int_in("cylinder columns", 3, 1024);
  p.cylinder.z_min = r.f64("cylinder z_min");
  p.cylinder.z_max = r.f64("cylinder z_max");
  p.cylinder.first_column_angle = r.f64("cylinder first_column_angle");
  p.cylinder.center.x() = r.f64("cylinder centre x");
  p.cylinder.center.y() = r.f64("cylinder centre y");
  p.model_window = r.int_in("model_window", 1, 1 << 30);
  ViewFilterParams<double>& f = p.filter;
  f.particles = r.int_in("filter particles", 1, 1000000);
  f.distance.kind = r.enumeration<ViewDistanceKind>("distance kind");
  f.distance.patch_norm = r.enumeration<HistogramNorm>("distance patch norm");
  f.distance.unseen = r.enumeration<UnseenTiles>("distance unseen tiles");
  f.distance.unseen_penalty = r.f64("distance unseen_penalty");
  f.motion.model = r.enumeration<ViewMotionModel>("motion model");
  f.motion.alpha = r.f64("motion alpha");
  f.motion.alpha_per_radian = r.f64("motion alpha_per_radian");
  f.motion.alpha_per_metre = r.f64("motion alpha_per_metre");
  f.resample_rate = r.f64("filter resample_rate");
  f.injection = r.boolean("filter injection");
  f.injection_rate = r.f64("filter injection_rate");
  f.temperature = r.f64("filter temperature");
  f.initialization = r.enumeration<ViewInitialization>("filter initialisation");
  f.initial_theta = r.f64("filter initial_theta");
  f.initial_z = r.f64("filter initial_z");
  p.confidence.window = r.f64("confidence window");
  p.confidence.average_cycles = r.int_in("confidence average_cycles", 1, 100000);
  p.min_trained_fraction = r.f64("min_trained_fraction");
  p.landmark_fraction = r.f64("landmark_fraction");
  if (r.boolean("twin_aware_motion")) p.components.set(TwinAwareMotionParams<double>{});
  p.seed = r.u32("seed");
  // Recorded before version 2: the feature ran without the twin contrast; before 3 without its
  // evidence; before 4 every trusted frame was learnt.
  double min_twin_contrast = 0, temperature = 0;
  TwinContrastParams<double> contrast;
  if (version >= 2) {
    min_twin_contrast = r.f64("min_twin_contrast");
    contrast.min_tiles = r.int_in("min_contrast_tiles", 1, 1 << 30);
    contrast.floor = r.f64("contrast_floor");
  }
  if (version >= 3) temperature = r.f64("contrast_evidence_temperature");
  if (min_twin_contrast > 0) contrast.gate = TwinContrastGateParams<double>{min_twin_contrast};
  if (temperature > 0) contrast.evidence = ContrastEvidenceParams<double>{temperature};
  if (contrast.gate || contrast.evidence) p.components.set(contrast);
  if (version >= 4) {
    const double distance = r.f64("training_outlier_distance");
    const int min_count = r.int_in("training_outlier_min_count", 1, 1 << 30);
    if (distance > 0) p.components.set(TrainingGuardParams<double>{distance, min_count});
  }
  try {
    p.validate();
  } catch (const InvalidArgument& e) {
    r.fail(at, detail::concat("segment parameters: ", e.what()));
  }
  return p;
}

/// A section recorded as its YAML text (version 5 on).
template <class Params>
Params read_section(Reader& r, const char* what) {
  const std::uint64_t text_at = r.offset() + 8;
  const std::string text = r.counted_text(what, what, kMaxSectionBytes);
  return parse_section<Params>(text, detail::concat(r.source(), ": byte ", text_at, ": ", what));
}

StreamSegment read_segment(Reader& r, const SymmetryGroupd& group, std::uint32_t version) {
  const std::uint64_t at = r.offset();
  StreamSegment s;
  if (version >= 5) {
    s.params = read_section<RoomAwarenessParams<double>>(r, "room_awareness parameters");
    s.combine = read_section<CombineParams<double>>(r, "combine parameters");
  } else {
    s.params = read_legacy_params(r, version);
    if (version >= 2) {  // version 1: the default floor, all it could have fused with
      const std::uint64_t combine_at = r.offset();
      s.combine.floor = r.f64("combine floor");
      try {
        s.combine.validate();
      } catch (const InvalidArgument& e) {
        r.fail(combine_at, e.what());
      }
    }
  }
  const std::uint32_t regions = r.count("region count", kMaxRegions);
  for (std::uint32_t i = 0; i < regions; ++i) {
    ViewRegion v;
    const std::uint32_t len = r.count("region label length", kMaxLabel);
    v.label = r.text(len, "region label");
    v.first_column = r.i32("region first_column");
    v.columns = r.i32("region columns");
    s.regions.push_back(std::move(v));
  }
  const bool training = r.boolean("model training flag");
  const std::uint64_t text_at = r.offset() + 8;
  std::istringstream text(r.counted_text("model", "background model", kMaxModelBytes));
  try {
    s.model = BackgroundModel<double>::load(text, "background model");
  } catch (const InputError& e) {
    r.fail(text_at, e.what());
  }
  s.model.set_training(training);
  // The instance must be constructible: the same checks as RoomAwareness's constructor, reported as
  // defects of the stream.
  try {
    RoomAwarenessd probe(group, s.params, s.regions);
    probe.set_model(s.model);
  } catch (const InvalidArgument& e) {
    r.fail(at, detail::concat("segment cannot be rebuilt: ", e.what()));
  }
  return s;
}

StreamFrame read_frame(Reader& r, int order, int tiles) {
  StreamFrame f;
  f.frame = r.i32("frame index");
  const std::uint64_t phase_at = r.offset();
  const std::uint8_t phase = r.u8("phase");
  if (phase > 1) r.fail(phase_at, detail::concat("phase: unknown value ", int(phase)));
  f.phase = phase == 1 ? TrialPhase::trial : TrialPhase::training;
  f.time = r.f64("time");
  f.truth = read_pose(r, "true pose");
  f.estimate = read_pose(r, "estimate");
  f.true_camera = read_camera(r, "true camera");
  f.motion.previous = read_camera(r, "previous camera");
  f.motion.current = read_camera(r, "current camera");
  const std::uint64_t flags_at = r.offset();
  const std::uint8_t flags = r.u8("flags");
  if (flags > 63) r.fail(flags_at, detail::concat("flags: unknown bits in ", int(flags)));
  f.train_background = (flags & 1) != 0;
  f.reset_confidences = (flags & 2) != 0;
  f.evidence_available = (flags & 4) != 0;
  f.localization_reset = (flags & 8) != 0;
  f.fallen = (flags & 16) != 0;
  f.penalised = (flags & 32) != 0;
  const std::uint64_t conf_at = r.offset();
  const std::uint32_t nc = r.u32("confidence count");
  if (nc != static_cast<std::uint32_t>(order))
    r.fail(conf_at, detail::concat("confidence count ", nc, ", the group has order ", order));
  f.confidence.reserve(nc);
  for (std::uint32_t m = 0; m < nc; ++m) f.confidence.push_back(r.f64("confidence"));
  const std::uint32_t nt = r.count("perceived tile count", static_cast<std::uint32_t>(tiles));
  f.perceived.reserve(nt);
  for (std::uint32_t i = 0; i < nt; ++i) {
    const int tile = r.int_in("perceived tile id", 0, tiles - 1);
    ColourHistogram<double> h;
    for (int b = 0; b < kColourBins; ++b) h[b] = r.f64("histogram bin");
    f.perceived.emplace_back(tile, h);
  }
  return f;
}

RecordedCamera read_recorded_camera(Reader& r) {
  const std::uint64_t at = r.offset();
  const double fx = r.f64("camera fx"), fy = r.f64("camera fy"), ox = r.f64("camera ox"), oy = r.f64("camera oy");
  const std::uint32_t width = r.count("camera width", kMaxImageSide), height = r.count("camera height", kMaxImageSide);
  RecordedCamera c;
  CameraMount<double>& m = c.mount;
  for (double* v : {&m.neck_height, &m.forward, &m.up, &m.camera_pitch, &m.camera_yaw, &m.camera_roll})
    *v = r.f64("camera mount");
  try {
    c.camera = PinholeCamerad(fx, fy, ox, oy, static_cast<int>(width), static_cast<int>(height));
  } catch (const InvalidArgument& e) {
    r.fail(at, detail::concat("camera record: ", e.what()));
  }
  const std::uint32_t n = r.count("field line count", kMaxFieldLines);
  for (std::uint32_t i = 0; i < n; ++i) {
    LineSegment<double> l;
    l.a.x() = r.f64("field line");
    l.a.y() = r.f64("field line");
    l.b.x() = r.f64("field line");
    l.b.y() = r.f64("field line");
    c.lines.push_back(l);
  }
  return c;
}

calibration::LineObservationFrame read_lines(Reader& r) {
  calibration::LineObservationFrame f;
  f.pose = read_pose(r, "line frame pose");
  f.head_yaw = r.f64("line frame head yaw");
  f.head_pitch = r.f64("line frame head pitch");
  const std::uint32_t n = r.count("line pixel count", kMaxLinePixels);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double u = r.f64("line pixel u"), v = r.f64("line pixel v");
    f.pixels.emplace_back(u, v);
  }
  return f;
}

calibration::ViewFrame read_view(Reader& r, const PinholeCamerad& camera) {
  calibration::ViewFrame v;
  v.pose = read_pose(r, "view pose");
  v.head_yaw = r.f64("view head yaw");
  v.head_pitch = r.f64("view head pitch");
  const std::uint64_t size_at = r.offset();
  v.width = static_cast<int>(r.count("view width", kMaxImageSide));
  v.height = static_cast<int>(r.count("view height", kMaxImageSide));
  if (const auto defect = calibration::view_size_defect(v.width, v.height, camera)) r.fail(size_at, *defect);
  const std::string bytes = r.text(2 * static_cast<std::uint64_t>(v.width) * static_cast<std::uint64_t>(v.height), "view image");
  v.yuyv.assign(bytes.begin(), bytes.end());
  return v;
}

}  // namespace

std::size_t Stream::frames() const {
  std::size_t n = 0;
  for (const auto& s : segments) n += s.frames.size();
  return n;
}

namespace {

/// Same group: same order, centre and mirror axes, exactly (a stream holds one group).
bool same_group(const SymmetryGroupd& a, const SymmetryGroupd& b) {
  if (a.order() != b.order() || a.center() != b.center() || a.mirror_axes().size() != b.mirror_axes().size())
    return false;
  for (std::size_t i = 0; i < a.mirror_axes().size(); ++i)
    if (a.mirror_axes()[i].point != b.mirror_axes()[i].point || a.mirror_axes()[i].angle != b.mirror_axes()[i].angle)
      return false;
  return true;
}

}  // namespace

StreamWriter::StreamWriter(std::ostream& out, const CombineParams<double>& combine) : out_(out), combine_(combine) {
  combine_.validate();
}

StreamWriter::~StreamWriter() {
  if (!finished_ && segments_ > 0 && std::uncaught_exceptions() == 0) {
    try {
      finish();
    } catch (const std::exception&) {
      // A destructor must not throw; callers who care call finish() themselves.
    }
  }
}

void StreamWriter::begin_segment(const RoomAwarenessd& fresh) {
  REORIENT_CHECK(!finished_, "StreamWriter::begin_segment: the stream is finished");
  if (segments_ == 0) {
    group_ = fresh.group();
    put_header(out_, group_);
  }
  REORIENT_CHECK(same_group(fresh.group(), group_), "StreamWriter::begin_segment: the feature's group (order ",
                 fresh.group().order(), ") is not the stream's (order ", group_.order(), ")");
  put_segment_header(out_, fresh.params(), combine_, fresh.regions(), fresh.model());
  ++segments_;
}

void StreamWriter::frame(const FrameRecord& r) {
  REORIENT_CHECK(!finished_, "StreamWriter::frame: the stream is finished");
  REORIENT_CHECK(segments_ > 0, "StreamWriter::frame: frame ", r.frame, " before the first segment");
  REORIENT_CHECK(r.confidence.size() == static_cast<std::size_t>(group_.order()), "StreamWriter::frame: frame ",
                 r.frame, " has ", r.confidence.size(), " confidences, the group has order ", group_.order());
  StreamFrame f;
  f.frame = r.frame;
  f.phase = r.phase;
  f.time = r.time;
  f.truth = r.truth;
  f.estimate = r.estimate;
  f.true_camera = r.true_camera;
  f.motion = r.motion;
  f.train_background = r.decision.train_background;
  f.reset_confidences = r.decision.reset_confidences;
  // run_trial's localization resets (see stream.hpp): reset_orientation() as a fall begins,
  // reinitialize() as a penalised robot is put back; both reset the confidences before the update.
  f.fallen = r.fallen;
  f.penalised = r.penalised;
  f.localization_reset = (r.fallen && !last_fallen_) || (!r.penalised && last_penalised_);
  last_fallen_ = r.fallen;
  last_penalised_ = r.penalised;
  f.confidence = r.confidence;
  f.evidence_available = r.evidence_available;
  f.perceived = r.perceived;
  put_frame(out_, f);
  ++frames_;
}

void StreamWriter::record(const FrameRecord& r) {
  if (r.feature_start) begin_segment(*r.feature_start);
  frame(r);
  if (r.camera) camera(*r.camera);
  if (r.lines) lines(*r.lines);
  if (r.view) view(*r.view);
}

void StreamWriter::camera(const RecordedCamera& c) {
  REORIENT_CHECK(!finished_, "StreamWriter::camera: the stream is finished");
  REORIENT_CHECK(segments_ > 0, "StreamWriter::camera: before the first segment (the header needs the group)");
  REORIENT_CHECK(!camera_, "StreamWriter::camera: the stream has its camera record already");
  c.mount.validate();
  camera_ = c;
  put_recorded_camera(out_, c);
}

void StreamWriter::lines(const calibration::LineObservationFrame& f) {
  REORIENT_CHECK(!finished_, "StreamWriter::lines: the stream is finished");
  REORIENT_CHECK(camera_, "StreamWriter::lines: line pixels before the camera record");
  put_lines(out_, f);
}

void StreamWriter::view(const calibration::ViewFrame& v) {
  REORIENT_CHECK(!finished_, "StreamWriter::view: the stream is finished");
  REORIENT_CHECK(camera_, "StreamWriter::view: a view before the camera record");
  if (const auto defect = calibration::view_frame_defect(v, camera_->camera)) throw InvalidArgument("StreamWriter::view: " + *defect);
  put_view(out_, v);
}

void StreamWriter::finish() {
  if (finished_) return;
  REORIENT_CHECK(segments_ > 0, "StreamWriter::finish: no segment was recorded (the header needs the group)");
  finished_ = true;
  put_u8(out_, static_cast<std::uint8_t>(kEndTag));
  put_u64(out_, frames_);
  out_.flush();
  if (!out_) throw InputError("StreamWriter: writing the stream failed");
}

void write_stream(std::ostream& out, const Stream& stream) {
  REORIENT_CHECK(stream.camera || (stream.lines.empty() && stream.views.empty()),
                 "write_stream: line pixels or views without a camera");
  if (stream.camera)
    for (const auto& v : stream.views)
      if (const auto defect = calibration::view_frame_defect(v, stream.camera->camera)) throw InvalidArgument("write_stream: " + *defect);
  put_header(out, stream.group);
  std::uint64_t frames = 0;
  for (const auto& s : stream.segments) {
    put_segment_header(out, s.params, s.combine, s.regions, s.model);
    for (const auto& f : s.frames) {
      put_frame(out, f);
      ++frames;
    }
  }
  if (stream.camera) put_recorded_camera(out, *stream.camera);
  for (const auto& f : stream.lines) put_lines(out, f);
  for (const auto& v : stream.views) put_view(out, v);
  put_u8(out, static_cast<std::uint8_t>(kEndTag));
  put_u64(out, frames);
  if (!out) throw InputError("write_stream: writing the stream failed");
}

Stream read_stream(std::istream& in, const std::string& source) {
  Reader r(in, source);
  char magic[sizeof kStreamMagic];
  r.bytes(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kStreamMagic, sizeof magic) != 0)
    r.fail(0, "not a reorient stream (bad magic, expected 'REORSTRM')");
  const std::uint64_t version_at = r.offset();
  const std::uint32_t version = r.u32("version");
  if (version < kStreamOldestVersion || version > kStreamVersion)
    r.fail(version_at, detail::concat("stream version ", version, ", this build reads versions ", kStreamOldestVersion,
                                      " to ", kStreamVersion));
  const std::uint64_t bins_at = r.offset();
  const std::uint32_t bins = r.u32("histogram bins");
  if (bins != static_cast<std::uint32_t>(kColourBins))
    r.fail(bins_at, detail::concat("histograms of ", bins, " bins, this build uses ", kColourBins));

  Stream s;
  const std::uint64_t group_at = r.offset();
  const int order = r.int_in("group order", 1, static_cast<int>(kMaxOrder));
  const double cx = r.f64("group centre x"), cy = r.f64("group centre y");
  const std::uint32_t axes = r.count("mirror axis count", kMaxMirrorAxes);
  std::vector<MirrorAxis<double>> mirror;
  for (std::uint32_t i = 0; i < axes; ++i) {
    const double px = r.f64("mirror axis point x"), py = r.f64("mirror axis point y");
    const double angle = r.f64("mirror axis angle");
    mirror.emplace_back(Eigen::Vector2d(px, py), angle);
  }
  try {
    s.group = SymmetryGroupd(order, Eigen::Vector2d(cx, cy), std::move(mirror));
  } catch (const InvalidArgument& e) {
    r.fail(group_at, detail::concat("bad symmetry group: ", e.what()));
  }

  std::uint64_t frames = 0;
  for (;;) {
    const std::uint64_t at = r.offset();
    const char tag = static_cast<char>(r.u8("record tag (a stream without its end record is truncated)"));
    if (tag == kEndTag) {
      const std::uint64_t count_at = r.offset();
      const std::uint64_t n = r.u64("end record frame count");
      if (n != frames) r.fail(count_at, detail::concat("end record counts ", n, " frames, the stream holds ", frames));
      if (!r.at_end()) r.fail(r.offset(), "data after the end record");
      break;
    }
    if (tag == kSegmentTag) {
      s.segments.push_back(read_segment(r, s.group, version));
    } else if (tag == kFrameTag) {
      if (s.segments.empty()) r.fail(at, "frame record before the first segment");
      StreamSegment& seg = s.segments.back();
      seg.frames.push_back(read_frame(r, order, seg.params.cylinder.rows * seg.params.cylinder.columns));
      ++frames;
    } else if (version >= 6 && tag == kCameraTag) {
      if (s.camera) r.fail(at, "a second camera record");
      s.camera = read_recorded_camera(r);
    } else if (version >= 6 && (tag == kLinesTag || tag == kViewTag)) {
      if (!s.camera) r.fail(at, tag == kLinesTag ? "line pixels before the camera record" : "a view before the camera record");
      if (tag == kLinesTag) s.lines.push_back(read_lines(r));
      else s.views.push_back(read_view(r, s.camera->camera));
    } else {
      r.fail(at, detail::concat("unknown record tag ", int(static_cast<unsigned char>(tag))));
    }
  }
  return s;
}

}  // namespace reorient::trials
