// Recorded streams and their offline replay (docs/trials.md, "Recorded streams and replay"): a short
// trial recorded through the observer, read back, replayed bit for bit with its own parameters and
// differently with others; corrupted streams are rejected with the byte offset named.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "reorient/config/robot_config.hpp"
#include "reorient/config/yaml_fields.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/evaluation.hpp"
#include "reorient/features/room_awareness/established_tiles_only.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_aware_motion.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"
#include "reorient/trials/replay.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/stream.hpp"
#include "reorient/trials/trial.hpp"

using namespace reorient;
using namespace reorient::trials;
using Catch::Contains;

namespace {

/// What the recording saw besides the stream: the e_mθ of each frame computed from the observer's view
/// particles and true view point, to compare with the replay's.
struct Recording {
  std::string bytes;
  std::vector<std::optional<double>> view_error;
  int segments{0};
  int available{0};
};

/// Records `scenario` (trial seed 7, room seed 1) through the observer.
Recording record_trial(const Scenario& s) {
  const TrialWorld world = make_world(s, 1);
  std::ostringstream out(std::ios::binary);
  Recording r;
  StreamWriter writer(out, s.robot ? s.robot->combine : CombineParams<double>{});
  std::optional<Cylinder<double>> cyl;
  TrialObserver obs;
  obs.on_frame = [&](const FrameRecord& f) {
    if (f.feature_start) {
      ++r.segments;
      cyl = f.feature_start->cylinder();
    }
    if (f.evidence_available) ++r.available;
    writer.record(f);
    const MeanViewPoint<double> mean = mean_view_point(*cyl, f.view_particles);
    r.view_error.push_back(mean.defined && f.true_view
                               ? std::optional<double>(view_angle_error(f.true_view->theta, mean.theta))
                               : std::nullopt);
  };
  run_trial(s, world, 7, obs);
  writer.finish();
  r.bytes = out.str();
  return r;
}

/// Built-in scenario `name` cut short: `training_s` of training, `timeout_s` of trial, one second
/// observed after a command.
Scenario shortened(const char* name, double training_s, double timeout_s) {
  Scenario s = builtin_scenario(name);
  s.training_s = training_s;
  s.timeout_s = timeout_s;
  s.observe_after_command_s = 1.0;
  return s;
}

/// A robot configuration whose cylinder is the one `s`'s world (room seed 1) sets up.
RobotConfig robot_on_world_cylinder(const Scenario& s) {
  RobotConfig robot;
  robot.room_awareness.cylinder = make_world(s, 1).cylinder;
  return robot;
}

/// A wrong-side trial cut short (10 s of training so that enough of the wall is trained for evidence,
/// 3 s of trial): a few hundred frames, well under a second.
const Recording& recording() {
  static const Recording rec = record_trial(shortened("wrong-side-head", 10.0, 3.0));
  return rec;
}

Stream read(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  return read_stream(in, "test.bin");
}

/// The byte offset an InputError names ("test.bin: byte N: ..."); -1 when there is none.
long long offset_in(const std::string& message) {
  const std::string key = "test.bin: byte ";
  const auto at = message.find(key);
  if (at == std::string::npos) return -1;
  return std::stoll(message.substr(at + key.size()));
}

/// The InputError message of reading `bytes` ("" when it reads).
std::string read_error(const std::string& bytes) {
  try {
    read(bytes);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void put_u32_at(std::string& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

void put_u64_at(std::string& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

/// Offset of the first frame record: right after the first segment's model text, whose byte count is
/// the u64 just before it.
std::size_t first_frame_at(const std::string& b) {
  const std::size_t text = b.find("reorient-background-model");
  REQUIRE(text != std::string::npos);
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i)
    n |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[text - 8 + static_cast<std::size_t>(i)])) << (8 * i);
  return text + static_cast<std::size_t>(n);
}

}  // namespace

TEST_CASE("A recorded trial reads back and re-encodes to the same bytes", "[trials][stream]") {
  const Recording& rec = recording();
  REQUIRE(rec.segments == 2);
  const Stream s = read(rec.bytes);
  REQUIRE(s.segments.size() == 2);
  CHECK(s.segments[0].frames.front().phase == TrialPhase::training);
  CHECK(s.segments[1].frames.front().phase == TrialPhase::trial);
  CHECK(s.frames() == rec.view_error.size());
  CHECK(s.group.order() == 2);
  CHECK(s.segments[0].params.seed != s.segments[1].params.seed);
  // The training segment starts from an empty model, the trial segment from the trained one.
  CHECK(s.segments[0].model.count(0) == 0);
  int seen = 0;
  for (int t = 0; t < s.segments[1].model.tiles(); ++t) seen += s.segments[1].model.seen(t) ? 1 : 0;
  CHECK(seen > 0);
  std::ostringstream again(std::ios::binary);
  write_stream(again, s);
  CHECK(again.str() == rec.bytes);
}

TEST_CASE("Replaying with the recorded parameters reproduces every confidence bit for bit", "[trials][stream][replay]") {
  const Recording& rec = recording();
  REQUIRE(rec.available > 0);  // the comparison covers frames with evidence, not only neutral ones
  const Stream s = read(rec.bytes);
  const ReplayResult r = replay(s, std::nullopt);
  CHECK(r.bit_identical);
  CHECK(r.differing_frames == 0);
  REQUIRE(r.frames.size() == rec.view_error.size());
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    INFO("frame " << i);
    CHECK(r.frames[i].view_error == rec.view_error[i]);
  }
  CHECK(r.view_error.count > 0);
  CHECK(r.trial_view_error.count > 0);
  CHECK(r.trial_view_error.count <= r.view_error.count);
  CHECK(r.view_error.rms >= r.view_error.mean);
  CHECK(r.view_error.max >= r.view_error.p90);
  CHECK(r.view_error.p90 >= r.view_error.median);
  CHECK(r.notes.empty());

  // The recorded params passed as an override are the same replay (the seeds stay the recorded ones).
  const ReplayResult same = replay(s, s.segments[0].params);
  CHECK(same.bit_identical);
  CHECK(same.view_error.mean == r.view_error.mean);
  CHECK(same.trial_view_error.rms == r.trial_view_error.rms);
}

TEST_CASE("Falls and penalties replay bit for bit: their confidence resets are recorded", "[trials][stream][replay]") {
  for (const char* name : {"fall-centre", "penalised"}) {
    INFO(name);
    Scenario s = shortened(name, 10.0, 10.0);  // past the end of the fall (3 s) and of the penalty (5 s)
    const Recording rec = record_trial(s);
    const Stream stream = read(rec.bytes);
    int resets = 0, away = 0;
    for (const auto& seg : stream.segments)
      for (const auto& f : seg.frames) {
        resets += f.localization_reset ? 1 : 0;
        away += f.fallen || f.penalised ? 1 : 0;
      }
    CHECK(resets == 1);
    CHECK(away > 0);
    const ReplayResult r = replay(stream, std::nullopt);
    CHECK(r.bit_identical);
    CHECK(r.differing_frames == 0);
  }
}

TEST_CASE("A robot configuration with the twin contrast on and another combine floor replays bit for bit", "[trials][stream][replay]") {
  Scenario s = shortened("wrong-side-head", 10.0, 3.0);
  RobotConfig robot = robot_on_world_cylinder(s);
  TwinContrastParams<double>& contrast = robot.room_awareness.components.set(TwinContrastParams<double>{});
  contrast.gate = TwinContrastGateParams<double>{0.05};
  contrast.evidence = ContrastEvidenceParams<double>{0.05};
  robot.combine.floor = 0.05;
  s.robot = robot;
  const Recording rec = record_trial(s);
  const Stream stream = read(rec.bytes);
  REQUIRE(stream.segments.size() == 2);
  CHECK(stream.segments[1].combine.floor == 0.05);
  CHECK(stream.segments[1].params.components.get<TwinContrastParams<double>>()->evidence->temperature == 0.05);
  CHECK(replay(stream, std::nullopt).bit_identical);
  // Without the contrast evidence the fusion gives other confidences.
  RoomAwarenessParams<double> off = stream.segments[0].params;
  off.components.get<TwinContrastParams<double>>()->evidence.reset();
  CHECK_FALSE(replay(stream, off).bit_identical);
}

TEST_CASE("A trial with established_tiles_only replays bit for bit: the phase says who vouched for the pose",
          "[trials][stream][replay]") {
  Scenario s = shortened("wrong-side-walk", 6.0, 6.0);
  RobotConfig robot = robot_on_world_cylinder(s);
  robot.room_awareness.components.set(EstablishedTilesOnlyParams<double>{3});
  s.robot = robot;
  const Recording rec = record_trial(s);
  const Stream stream = read(rec.bytes);
  REQUIRE(stream.segments.size() == 2);
  CHECK(stream.segments[1].params.components.get<EstablishedTilesOnlyParams<double>>()->min_count == 3);
  CHECK(replay(stream, std::nullopt).bit_identical);
  // Without it play learns tiles the training never established, and the confidences differ.
  RoomAwarenessParams<double> off = stream.segments[0].params;
  off.components.erase<EstablishedTilesOnlyParams<double>>();
  CHECK_FALSE(replay(stream, off).bit_identical);
}

TEST_CASE("A trial in the hexagonal arena replays bit for bit with its six twins", "[trials][stream][replay]") {
  Scenario s = shortened("hexagon-wrong-twin", 10.0, 3.0);
  const Recording rec = record_trial(s);
  const Stream stream = read(rec.bytes);
  CHECK(stream.group.order() == 6);
  REQUIRE_FALSE(stream.segments.empty());
  CHECK(stream.segments[0].params.cylinder.columns % 6 == 0);
  CHECK(stream.segments[0].frames.front().confidence.size() == 6);
  const ReplayResult r = replay(stream, std::nullopt);
  CHECK(r.bit_identical);
  CHECK(r.view_error.count > 0);
}

TEST_CASE("Replaying with other filter parameters runs and gives other confidences", "[trials][stream][replay]") {
  const Stream s = read(recording().bytes);
  const ReplayResult base = replay(s, std::nullopt);

  RoomAwarenessParams<double> fewer = s.segments[0].params;
  fewer.filter.particles = 40;
  const ReplayResult a = replay(s, fewer);
  REQUIRE(a.frames.size() == base.frames.size());
  CHECK_FALSE(a.bit_identical);
  CHECK(a.differing_frames > 0);
  CHECK(a.segments[0].params.filter.particles == 40);
  CHECK(a.segments[1].params.seed == s.segments[1].params.seed);
  bool confidences_differ = false;
  for (std::size_t i = 0; i < a.frames.size(); ++i)
    confidences_differ = confidences_differ || a.frames[i].confidence != base.frames[i].confidence;
  CHECK(confidences_differ);

  RoomAwarenessParams<double> chi2 = s.segments[0].params;
  chi2.filter.distance.kind = ViewDistanceKind::chi2;
  const ReplayResult b = replay(s, chi2);
  CHECK_FALSE(b.bit_identical);
  CHECK(b.view_error.count > 0);

  // Another seed for every segment changes the draws, hence the confidences.
  RoomAwarenessParams<double> seeded = s.segments[0].params;
  seeded.seed = 12345;
  CHECK(replay(s, seeded).bit_identical);  // the recorded seeds are kept by default
  const ReplayResult c = replay(s, seeded, SeedPolicy::from_override);
  CHECK_FALSE(c.bit_identical);
  CHECK(c.segments[0].params.seed == 12345);

  // A model window the recorded model does not have is reported, not silently dropped.
  RoomAwarenessParams<double> window = s.segments[0].params;
  window.model_window = 20;
  const ReplayResult d = replay(s, window);
  CHECK(d.bit_identical);
  REQUIRE(d.notes.size() == 2);
  CHECK_THAT(d.notes[0], Contains("model_window 20"));
}

TEST_CASE("An override with another cylinder is rejected naming the field", "[trials][stream][replay]") {
  const Stream s = read(recording().bytes);
  RoomAwarenessParams<double> p = s.segments[0].params;
  p.cylinder.radius = 4.5;
  CHECK_THROWS_AS(replay(s, p), InvalidArgument);
  CHECK_THROWS_WITH(replay(s, p), Contains("radius") && Contains("4.5"));
  p = s.segments[0].params;
  p.cylinder.columns = 24;
  CHECK_THROWS_WITH(replay(s, p), Contains("columns") && Contains("24") && Contains("26"));
  p = s.segments[0].params;
  p.cylinder.wall_offset = Eigen::Vector2d(0.0, 0.25);
  CHECK_THROWS_WITH(replay(s, p), Contains("wall_offset y") && Contains("0.25"));
  p = s.segments[0].params;
  p.filter.particles = 0;
  CHECK_THROWS_AS(replay(s, p), InvalidArgument);
}

TEST_CASE("Every room-awareness parameter and component is recorded through the schema", "[trials][stream]") {
  const Stream s = read(recording().bytes);
  Stream changed = s;
  for (auto& seg : changed.segments) {
    seg.params.components.set(TwinAwareMotionParams<double>{});
    TwinContrastParams<double>& c = seg.params.components.set(TwinContrastParams<double>{});
    c.min_tiles = 5;
    c.floor = 0.125;
    c.gate = TwinContrastGateParams<double>{0.25};
    c.evidence = ContrastEvidenceParams<double>{0.0625};
    seg.params.components.set(TrainingGuardParams<double>{0.1875, 7});
    seg.params.filter.motion.alpha = 0.1 + 0.2;  // a double with no short decimal form
    seg.combine.floor = 1.0 / 3.0;
  }
  std::ostringstream out(std::ios::binary);
  write_stream(out, changed);
  const Stream back = read(out.str());
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(section_to_yaml(back.segments[k].params) == section_to_yaml(changed.segments[k].params));
    CHECK(back.segments[k].combine.floor == 1.0 / 3.0);
    CHECK(back.segments[k].params.filter.motion.alpha == 0.1 + 0.2);
  }
  REQUIRE(back.segments[1].params.components.get<TwinContrastParams<double>>());
  CHECK(*back.segments[1].params.components.get<TwinContrastParams<double>>() == *changed.segments[1].params.components.get<TwinContrastParams<double>>());
  CHECK(*back.segments[1].params.components.get<TrainingGuardParams<double>>() == *changed.segments[1].params.components.get<TrainingGuardParams<double>>());
  // The section is plain YAML inside the stream.
  CHECK(out.str().find("training_guard:\n  max_distance: 0.1875\n  min_count: 7\n") != std::string::npos);
}

namespace {

std::string fixture(const char* name) {
  return reorient::read_text_file(std::string(REORIENT_SOURCE_DIR "/tests/data/") + name, "stream fixture");
}

/// Erases `bytes` bytes that end `before_seed_end` bytes before each segment's model text (the model's
/// text is preceded by its u64 byte count, its bool training flag and the u32 region count 0).
std::string erase_before_model(std::string b, std::size_t end_offset, std::size_t bytes) {
  std::size_t from = 0;
  for (int k = 0; k < 2; ++k) {
    const std::size_t at = b.find("reorient-background-model", from);
    REQUIRE(at != std::string::npos);
    b.erase(at - 8 - 1 - 4 - end_offset - bytes, bytes);
    from = at - bytes + 1;
  }
  return b;
}

}  // namespace

TEST_CASE("The ideal world reproduces a trial recorded before the conditions existed, frame for frame",
          "[trials][stream][conditions]") {
  // stream_v4_default.bin: wrong-side-head, 10 s training, 3 s trial, trial seed 7, room seed 1, the default
  // configuration of its day (the twin-aware F^R and the ambiguity pause on), recorded by the simulator
  // of its day; `ideal` must render, perceive and decide exactly as it did.
  const Stream recorded = read(fixture("stream_v4_default.bin"));
  Scenario s = shortened("wrong-side-head", 10.0, 3.0);
  s.conditions = Conditions::ideal;
  RobotConfig robot;
  robot.room_awareness.components.set(TwinAwareMotionParams<double>{});
  robot.controller.ambiguity_pause.emplace();
  s.robot = robot;
  const Stream now = read(record_trial(s).bytes);
  REQUIRE(now.segments.size() == recorded.segments.size());
  for (std::size_t k = 0; k < now.segments.size(); ++k) {
    const auto& a = now.segments[k].frames;
    const auto& b = recorded.segments[k].frames;
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      INFO("segment " << k << ", frame " << i);
      CHECK(a[i].perceived == b[i].perceived);
      CHECK(a[i].confidence == b[i].confidence);
      CHECK(a[i].train_background == b[i].train_background);
      CHECK(a[i].estimate.x() == b[i].estimate.x());
    }
  }
  // The realistic world is another world: the same seeds perceive something else.
  s.conditions = Conditions::realistic;
  const Stream real = read(record_trial(s).bytes);
  REQUIRE_FALSE(real.segments.empty());
  CHECK_FALSE(real.segments[0].frames[5].perceived == recorded.segments[0].frames[5].perceived);
}

TEST_CASE("Version 1-4 streams read into the components their switches became and replay bit for bit",
          "[trials][stream]") {
  // Recorded by the version 4 writer: wrong-side-head (10 s training, 3 s trial, seed 7), the default
  // configuration of its day (twin-aware motion on, every other addition off).
  const std::string v4 = fixture("stream_v4_default.bin");
  const Stream four = read(v4);
  REQUIRE(four.segments.size() == 2);
  CHECK(four.segments[1].params.components.get<TwinAwareMotionParams<double>>());
  CHECK_FALSE(four.segments[1].params.components.get<TwinContrastParams<double>>());
  CHECK_FALSE(four.segments[1].params.components.get<TrainingGuardParams<double>>());
  CHECK(replay(four, std::nullopt).bit_identical);

  // After the seed, version 4 has f64 min_twin_contrast, i32 min_contrast_tiles, f64 contrast_floor
  // (version 2), f64 contrast_evidence_temperature (version 3), f64 training_outlier_distance and i32
  // training_outlier_min_count (version 4), then the f64 combine floor (version 2).
  std::string v3 = erase_before_model(v4, 8, 12);
  put_u32_at(v3, 8, 3);
  std::string v2 = erase_before_model(v4, 8, 20);
  put_u32_at(v2, 8, 2);
  std::string v1 = erase_before_model(v4, 0, 8 + 4 + 8 + 8 + 8 + 4 + 8);
  put_u32_at(v1, 8, 1);
  for (const std::string* old : {&v3, &v2, &v1}) {
    const Stream s = read(*old);
    REQUIRE(s.segments.size() == 2);
    CHECK(s.segments[1].params.seed == four.segments[1].params.seed);
    CHECK(s.segments[1].params.components.get<TwinAwareMotionParams<double>>());
    CHECK_FALSE(s.segments[1].params.components.get<TwinContrastParams<double>>());
    CHECK_FALSE(s.segments[1].params.components.get<TrainingGuardParams<double>>());
    CHECK(s.segments[1].combine.floor == four.segments[1].combine.floor);
    CHECK(replay(s, std::nullopt).bit_identical);
  }

  // Recorded by the version 4 writer with every addition on: min_twin_contrast 0.05, min_contrast_tiles
  // 4, contrast_floor 0.15, contrast_evidence_temperature 0.05, training_outlier_distance 0.15,
  // training_outlier_min_count 8, combine floor 0.05.
  const Stream on = read(fixture("stream_v4_components.bin"));
  REQUIRE(on.segments.size() == 2);
  const RoomAwarenessParams<double>& p = on.segments[1].params;
  CHECK(p.components.get<TwinAwareMotionParams<double>>());
  const auto* contrast = p.components.get<TwinContrastParams<double>>();
  REQUIRE(contrast);
  CHECK(contrast->min_tiles == 4);
  CHECK(contrast->floor == 0.15);
  REQUIRE(contrast->gate);
  CHECK(contrast->gate->open_at == 0.05);
  REQUIRE(contrast->evidence);
  CHECK(contrast->evidence->temperature == 0.05);
  const auto* guard = p.components.get<TrainingGuardParams<double>>();
  REQUIRE(guard);
  CHECK(*guard == TrainingGuardParams<double>{0.15, 8});
  CHECK(on.segments[1].combine.floor == 0.05);
  CHECK(replay(on, std::nullopt).bit_identical);
  // Re-encoded in the current version, the same stream replays the same.
  std::ostringstream current(std::ios::binary);
  write_stream(current, on);
  CHECK(replay(read(current.str()), std::nullopt).bit_identical);
}

TEST_CASE("A truncated stream is rejected with the offset of the missing field", "[trials][stream][errors]") {
  const std::string& full = recording().bytes;
  const std::size_t frame = first_frame_at(full);
  for (std::size_t cut : {std::size_t(0), std::size_t(5), std::size_t(10), std::size_t(17), std::size_t(30),
                          frame - 100, frame - 1, frame, frame + 50, full.size() / 2, full.size() - 9,
                          full.size() - 1}) {
    INFO("cut at " << cut << " of " << full.size());
    const std::string msg = read_error(full.substr(0, cut));
    CHECK_THAT(msg, Contains("test.bin") && Contains("truncated"));
    const long long at = offset_in(msg);
    CHECK(at >= 0);
    CHECK(at <= static_cast<long long>(cut));
  }
}

TEST_CASE("Bad magic or another version or absurd counts are rejected with their offset", "[trials][stream][errors]") {
  const std::string& full = recording().bytes;

  std::string magic = full;
  magic[0] = 'X';
  CHECK_THAT(read_error(magic), Contains("byte 0:") && Contains("magic"));
  CHECK_THAT(read_error("hello, this is not a stream at all"), Contains("magic"));

  std::string version = full;
  put_u32_at(version, 8, kStreamVersion + 1);
  CHECK_THAT(read_error(version), Contains("byte 8:") && Contains("version " + std::to_string(kStreamVersion + 1)));
  put_u32_at(version, 8, 0);
  CHECK_THAT(read_error(version), Contains("byte 8:") && Contains("version 0"));

  // The model's byte count at its limit and beyond: an absurd size is refused before anything is read,
  // a large one that the data does not hold ends as a truncation (memory follows the bytes that arrive).
  const std::size_t text = full.find("reorient-background-model");
  std::string huge = full;
  put_u64_at(huge, text - 8, std::numeric_limits<std::uint64_t>::max());
  const std::string huge_msg = read_error(huge);
  CHECK_THAT(huge_msg, Contains("model byte count") && Contains("limit"));
  CHECK(offset_in(huge_msg) == static_cast<long long>(text - 8));
  std::string large = full;
  put_u64_at(large, text - 8, std::uint64_t(1) << 29);
  CHECK_THAT(read_error(large), Contains("truncated") || Contains("background model"));

  // The first frame: tag, i32 frame, u8 phase, f64 time, 2 poses, 3 cameras, flags, then the counts.
  const std::size_t frame = first_frame_at(full);
  REQUIRE(full[frame] == 'F');
  const std::size_t conf_count = frame + 1 + 4 + 1 + 8 + 6 * 8 + 15 * 8 + 1;
  std::string conf = full;
  put_u32_at(conf, conf_count, 3);
  const std::string conf_msg = read_error(conf);
  CHECK_THAT(conf_msg, Contains("confidence count 3"));
  CHECK(offset_in(conf_msg) == static_cast<long long>(conf_count));
  const std::size_t tile_count = conf_count + 4 + 2 * 8;
  std::string tiles = full;
  put_u32_at(tiles, tile_count, 0x7fffffff);
  const std::string tiles_msg = read_error(tiles);
  CHECK_THAT(tiles_msg, Contains("perceived tile count") && Contains("limit"));
  CHECK(offset_in(tiles_msg) == static_cast<long long>(tile_count));

  // A NaN time.
  std::string nan = full;
  const double q = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t bits = 0;
  std::memcpy(&bits, &q, sizeof bits);
  put_u64_at(nan, frame + 6, bits);
  const std::string nan_msg = read_error(nan);
  CHECK_THAT(nan_msg, Contains("time is not finite"));
  CHECK(offset_in(nan_msg) == static_cast<long long>(frame + 6));

  // An unknown record tag and bytes after the end record.
  std::string tag = full;
  tag[frame] = 'Z';
  CHECK_THAT(read_error(tag), Contains("byte " + std::to_string(frame) + ":") && Contains("record tag"));
  CHECK_THAT(read_error(full + "x"), Contains("after the end record"));
}

TEST_CASE("A stream writer refuses frames without a segment and features of another group", "[trials][stream][errors]") {
  std::ostringstream out(std::ios::binary);
  StreamWriter w(out);
  FrameRecord r;
  r.confidence = {0.5, 0.5};
  CHECK_THROWS_AS(w.frame(r), InvalidArgument);
  CHECK_THROWS_AS(w.finish(), InvalidArgument);
  const SymmetryGroupd group(2, Eigen::Vector2d::Zero());
  w.begin_segment(RoomAwarenessd(group));
  const SymmetryGroupd other(4, Eigen::Vector2d::Zero());
  RoomAwarenessParams<double> p;
  p.cylinder.columns = 24;
  CHECK_THROWS_AS(w.begin_segment(RoomAwarenessd(other, p)), InvalidArgument);
  r.confidence = {0.5, 0.5, 0.0};
  CHECK_THROWS_AS(w.frame(r), InvalidArgument);
  w.finish();
  // A segment without frames is a valid stream; its replay compares nothing.
  const Stream s = read(out.str());
  REQUIRE(s.segments.size() == 1);
  CHECK(s.segments[0].frames.empty());
  const ReplayResult rr = replay(s, std::nullopt);
  CHECK(rr.bit_identical);
  CHECK(rr.view_error.count == 0);
}

TEST_CASE("A stream records the training's line pixels and views for the calibrations, and the trial runs the same",
          "[trials][stream][calibration]") {
  Scenario s = builtin_scenario("wrong-side-head");
  s.training_s = 3.0;
  s.timeout_s = 1.0;
  const TrialWorld world = make_world(s, 1);
  std::ostringstream out(std::ios::binary);
  StreamWriter writer(out);
  TrialObserver obs;
  obs.record_lines = true;
  obs.view_stride = 4;
  int training = 0, with_lines = 0, with_view = 0;
  obs.on_frame = [&](const FrameRecord& f) {
    if (f.phase == TrialPhase::training) ++training;
    if (f.lines) {
      ++with_lines;
      CHECK(f.phase == TrialPhase::training);
      CHECK(f.lines->pose.translation() == f.estimate.translation());
    }
    if (f.view) ++with_view;
    writer.record(f);
  };
  const TrialResult recorded = run_trial(s, world, 7, obs);
  writer.finish();
  // The line pixels come from their own random stream: the trial is the one run without an observer.
  const TrialResult plain = run_trial(s, world, 7);
  CHECK(recorded.final_pose_error_m == plain.final_pose_error_m);
  CHECK(recorded.first_command == plain.first_command);

  const Stream st = read(out.str());
  REQUIRE(st.camera);
  CHECK(st.camera->camera.width() == s.width);
  CHECK(st.camera->mount == CameraMount<double>{});
  CHECK(st.camera->lines.size() > 10);
  CHECK(with_lines == training);
  CHECK(static_cast<int>(st.lines.size()) == training);
  CHECK(static_cast<int>(st.views.size()) == with_view);
  CHECK(with_view == (training + 3) / 4);
  std::size_t pixels = 0;
  for (const auto& f : st.lines) pixels += f.pixels.size();
  CHECK(pixels > 100u * st.lines.size() / 10);
  REQUIRE_FALSE(st.views.empty());
  CHECK(st.views[0].yuyv.size() == std::size_t(2 * s.width * s.height));
  // The Y bytes are an image, not zeros.
  CHECK(*std::max_element(st.views[0].yuyv.begin(), st.views[0].yuyv.end()) > 50);

  // Re-encoded and read again: the same records (write_stream puts them after the frames).
  std::ostringstream again(std::ios::binary);
  write_stream(again, st);
  const Stream back = read(again.str());
  REQUIRE(back.camera);
  REQUIRE(back.lines.size() == st.lines.size());
  CHECK(back.lines.back().pixels == st.lines.back().pixels);
  CHECK(back.lines.back().head_yaw == st.lines.back().head_yaw);
  REQUIRE(back.views.size() == st.views.size());
  CHECK(back.views.back().yuyv == st.views.back().yuyv);
  CHECK(back.views.back().pose.heading() == st.views.back().pose.heading());
}

TEST_CASE("Line pixels or views without a camera record, or views of another size, are refused", "[trials][stream][errors]") {
  std::ostringstream out(std::ios::binary);
  StreamWriter w(out);
  const SymmetryGroupd group(2, Eigen::Vector2d::Zero());
  w.begin_segment(RoomAwarenessd(group));
  calibration::LineObservationFrame lines;
  lines.pixels = {Eigen::Vector2d(1, 2)};
  CHECK_THROWS_AS(w.lines(lines), InvalidArgument);
  calibration::ViewFrame view;
  view.width = 4;
  view.height = 2;
  view.yuyv.assign(16, 128);
  CHECK_THROWS_AS(w.view(view), InvalidArgument);
  RecordedCamera camera;
  camera.camera = PinholeCamerad::nao_v4(4, 2);
  w.camera(camera);
  CHECK_THROWS_AS(w.camera(camera), InvalidArgument);
  w.lines(lines);
  w.view(view);
  view.yuyv.pop_back();
  CHECK_THROWS_WITH(w.view(view), Contains("15 bytes") && Contains("16"));
  view.width = 6;
  view.yuyv.assign(24, 0);
  CHECK_THROWS_WITH(w.view(view), Contains("6 x 2") && Contains("4 x 2"));
  w.finish();
  const std::string good = out.str();
  const Stream s = read(good);
  REQUIRE(s.lines.size() == 1);
  CHECK(s.lines[0].pixels[0] == Eigen::Vector2d(1, 2));
  REQUIRE(s.views.size() == 1);

  // The line record moved in front of the camera record: refused with its offset. Sizes: the camera
  // record 1 + 4·8 + 2·4 + 6·8 + 4 bytes (no lines), the line record 1 + 3·8 + 2·8 + 4 + 2·8, the view
  // 1 + 3·8 + 2·8 + 2·4 + 16, the end 1 + 8.
  const std::size_t camera_bytes = 93, line_bytes = 61, view_bytes = 65;
  const std::size_t camera_at = good.size() - 9 - view_bytes - line_bytes - camera_bytes;
  REQUIRE(good[camera_at] == 'C');
  REQUIRE(good[camera_at + camera_bytes] == 'L');
  const std::string swapped = good.substr(0, camera_at) + good.substr(camera_at + camera_bytes, line_bytes) +
                              good.substr(camera_at, camera_bytes) + good.substr(camera_at + camera_bytes + line_bytes);
  CHECK_THAT(read_error(swapped),
             Contains("byte " + std::to_string(camera_at) + ":") && Contains("line pixels before the camera record"));
  // A view whose size is not the camera's.
  std::string wide = good;
  put_u32_at(wide, camera_at + camera_bytes + line_bytes + 41, 6);
  CHECK_THAT(read_error(wide), Contains("6 x 2") && Contains("4 x 2"));
  Stream orphan = s;
  orphan.camera.reset();
  std::ostringstream ignored(std::ios::binary);
  CHECK_THROWS_AS(write_stream(ignored, orphan), InvalidArgument);
}

TEST_CASE("Replay modes for the filter experiments: particle count, a start on the true view, the ideal measurement",
          "[trials][stream][replay]") {
  const Stream s = read(recording().bytes);
  ReplayMode few;
  few.particles = 7;
  const ReplayResult r7 = replay(s, std::nullopt, SeedPolicy::recorded, few);
  for (const auto& seg : r7.segments) CHECK(seg.params.filter.particles == 7);
  CHECK_FALSE(r7.bit_identical);

  // One particle on the true view point: the first frame's view error is only what one cycle's motion
  // noise and measurement moved it (Fig. 4.7's setup).
  ReplayMode start;
  start.init_true_view = true;
  start.particles = 1;
  const ReplayResult one = replay(s, std::nullopt, SeedPolicy::recorded, start);
  REQUIRE_FALSE(one.frames.empty());
  REQUIRE(one.frames.front().view_error);
  CHECK(*one.frames.front().view_error < 0.1);
  for (const auto& seg : one.segments) CHECK(seg.params.filter.initialization == ViewInitialization::given);

  // The ideal measurement runs the view filter alone: the confidences stay at their reset values, the
  // view errors are its own.
  ReplayMode ideal;
  ideal.measurement = Measurement::ideal;
  const ReplayResult r = replay(s, std::nullopt, SeedPolicy::recorded, ideal);
  REQUIRE(r.frames.size() == replay(s, std::nullopt).frames.size());
  for (const auto& f : r.frames) CHECK(f.confidence == r.frames.front().confidence);
  CHECK(r.view_error.count > 0);
  ideal.ideal_sigma_m = 0.2;  // below 1/√(2π) m eq. 3.24 turns negative
  CHECK_THROWS_WITH(replay(s, std::nullopt, SeedPolicy::recorded, ideal), Contains("sigma"));
  ReplayMode none;
  none.particles = 0;
  CHECK_THROWS_WITH(replay(s, std::nullopt, SeedPolicy::recorded, none), Contains("particles"));
}

TEST_CASE("Without a measurement or motion noise the static model leaves the view particles where they start",
          "[trials][stream][replay]") {
  const Stream s = read(recording().bytes);
  RoomAwarenessParams<double> still = s.segments[0].params;
  still.filter.motion.model = ViewMotionModel::static_noise;
  still.filter.motion.alpha = 0;
  still.filter.motion.alpha_per_radian = 0;
  still.filter.motion.alpha_per_metre = 0;
  ReplayMode none;
  none.measurement = Measurement::none;
  none.init_true_view = true;
  none.particles = 1;
  const ReplayResult r = replay(s, still, SeedPolicy::recorded, none);
  REQUIRE(r.frames.size() == s.frames());
  // The particle stays on the true view point of its segment's first frame: each frame's e_mθ is how far
  // the true view point has moved from there since.
  std::size_t i = 0, defined = 0;
  for (const StreamSegment& seg : s.segments) {
    const Cylinder<double> cylinder(seg.params.cylinder);
    const auto start = expected_view_point(cylinder, seg.frames.front().true_camera);
    REQUIRE(start);
    for (const StreamFrame& f : seg.frames) {
      const ReplayFrame& rf = r.frames[i++];
      INFO("frame " << rf.frame);
      CHECK(rf.angular_variance == 0);
      const auto truth = expected_view_point(cylinder, f.true_camera);
      REQUIRE(rf.view_error.has_value() == truth.has_value());
      if (!truth) continue;
      ++defined;
      CHECK(*rf.view_error == Approx(view_angle_error(truth->theta, start->theta)).margin(1e-12));
    }
  }
  CHECK(defined > s.frames() / 2);
  CHECK(r.view_error.max > 0.5);  // the head sweeps ±π/2 away from the particle
  for (const ReplayFrame& f : r.frames) CHECK(f.confidence == r.frames.front().confidence);

  // Particles spread evenly round the wall cancel out (no mean view point) and, not moving, keep doing
  // so on every frame; with noise they stop cancelling.
  RoomAwarenessParams<double> spread = still;
  spread.filter.initialization = ViewInitialization::uniform;
  ReplayMode many;
  many.measurement = Measurement::none;
  many.particles = 50;
  const ReplayResult even = replay(s, spread, SeedPolicy::recorded, many);
  CHECK(even.view_error.count == 0);
  spread.filter.motion.alpha = 0.05;
  CHECK(replay(s, spread, SeedPolicy::recorded, many).view_error.count > s.frames() / 2);

  // With noise the particle moves off that point.
  RoomAwarenessParams<double> noisy = still;
  noisy.filter.motion.alpha = 0.05;
  const ReplayResult n = replay(s, noisy, SeedPolicy::recorded, none);
  REQUIRE(n.frames.size() == r.frames.size());
  std::size_t moved = 0;
  for (std::size_t k = 0; k < n.frames.size(); ++k)
    if (n.frames[k].view_error && r.frames[k].view_error &&
        std::abs(*n.frames[k].view_error - *r.frames[k].view_error) > 1e-6)
      ++moved;
  CHECK(moved > n.frames.size() / 2);
}
