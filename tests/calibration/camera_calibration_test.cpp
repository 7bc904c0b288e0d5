// The camera calibration recovers where the camera sits on the head from line pixels of a head sweep,
// refuses data that cannot determine it, and names what is wrong.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/error.hpp"
#include "reorient/sim/line_pixels.hpp"
#include "reorient/sim/random_draws.hpp"
#include "reorient/sim/true_camera.hpp"

using namespace reorient;
using namespace reorient::calibration;
using Catch::Contains;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180;

/// `frames` frames of a robot standing at the sideline start of the trials, sweeping its head ±90° in
/// 8 s at 10 Hz, seen by a camera with `offsets`.
std::vector<LineObservationFrame> sweep(const sim::CameraOffsets& offsets, int frames, const sim::LinePixelParams& lp,
                                        std::uint32_t seed, double amplitude = 1.5707963267948966) {
  const SplFieldModel<double> field;
  const auto lines = field_line_segments(field);
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  std::mt19937 rng(seed);
  std::vector<LineObservationFrame> out;
  for (int k = 0; k < frames; ++k) {
    LineObservationFrame f;
    f.pose = Pose2d(-1.5, -2.0, 1.5707963267948966);
    f.head_yaw = amplitude * std::sin(2 * 3.14159265358979323846 * (k / 10.0) / 8.0);
    f.head_pitch = 0.0;
    const CameraExtrinsicsd truth = sim::true_extrinsics(CameraMount<double>{}, offsets, {}, f.head_yaw, f.head_pitch);
    f.pixels = sim::line_pixels(lines, f.pose, truth, camera, lp, rng);
    out.push_back(std::move(f));
  }
  return out;
}

sim::CameraOffsets draw(std::mt19937& rng) {
  sim::CameraOffsets o;
  o.yaw = (6 * sim::unit(rng) - 3) * kDeg;
  o.pitch = (6 * sim::unit(rng) - 3) * kDeg;
  o.roll = (6 * sim::unit(rng) - 3) * kDeg;
  o.neck_height = (0.02 * sim::unit(rng) - 0.01);
  return o;
}

}  // namespace

TEST_CASE("Exact line pixels give the camera's offsets back", "[calibration]") {
  sim::LinePixelParams exact;
  exact.noise_px = 0;
  exact.false_fraction = 0;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 3; ++trial) {
    const sim::CameraOffsets o = draw(rng);
    const auto frames = sweep(o, 120, exact, 10 + trial);
    const SplFieldModel<double> field;
    const CameraCalibration c = calibrate_camera(frames, field_line_segments(field), CameraMount<double>{},
                                                 PinholeCamerad::nao_v4(160, 120));
    CHECK(c.offsets.yaw == Approx(o.yaw).margin(2e-4));
    CHECK(c.offsets.pitch == Approx(o.pitch).margin(2e-4));
    CHECK(c.offsets.roll == Approx(o.roll).margin(2e-4));
    CHECK(c.offsets.neck_height == Approx(o.neck_height).margin(5e-4));
    CHECK(c.mount.camera_pitch == Approx(CameraMount<double>{}.camera_pitch + c.offsets.pitch));
    CHECK(c.rms_px < 0.2);
    CHECK(c.frames_used > 100);
    CHECK_FALSE(c.summary.empty());
  }
}

TEST_CASE("From a noisy head sweep with false points the offsets are recovered within 0.2 degrees RMS",
          "[calibration]") {
  // 200 frames, 1 px detection noise, 5 % false points, offsets drawn in ±3° and ±10 mm.
  std::mt19937 rng(21);
  double se[4] = {0, 0, 0, 0};
  const int seeds = 10;
  const SplFieldModel<double> field;
  for (int s = 0; s < seeds; ++s) {
    const sim::CameraOffsets o = draw(rng);
    const CameraCalibration c = calibrate_camera(sweep(o, 200, {}, 100 + s), field_line_segments(field),
                                                 CameraMount<double>{}, PinholeCamerad::nao_v4(160, 120));
    se[0] += std::pow(c.offsets.yaw - o.yaw, 2);
    se[1] += std::pow(c.offsets.pitch - o.pitch, 2);
    se[2] += std::pow(c.offsets.roll - o.roll, 2);
    se[3] += std::pow(c.offsets.neck_height - o.neck_height, 2);
    // The reported standard deviations are of the size of the errors, not orders below them.
    CHECK(c.std.pitch > 0);
    CHECK(std::abs(c.offsets.pitch - o.pitch) < 6 * c.std.pitch + 0.05 * kDeg);
  }
  CHECK(std::sqrt(se[0] / seeds) < 0.2 * kDeg);
  CHECK(std::sqrt(se[1] / seeds) < 0.2 * kDeg);
  CHECK(std::sqrt(se[2] / seeds) < 0.2 * kDeg);
  CHECK(std::sqrt(se[3] / seeds) < 0.005);
}

TEST_CASE("Data that cannot determine the mount are refused with the counts", "[calibration]") {
  const SplFieldModel<double> field;
  const auto lines = field_line_segments(field);
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  sim::LinePixelParams exact;
  exact.false_fraction = 0;
  // Too few frames.
  const auto few = sweep({}, 10, exact, 1);
  CHECK_THROWS_AS(calibrate_camera(few, lines, CameraMount<double>{}, camera), CalibrationError);
  CHECK_THROWS_WITH(calibrate_camera(few, lines, CameraMount<double>{}, camera), Contains("10 of 10 frames") && Contains("20 needed"));
  // No line pixels at all.
  std::vector<LineObservationFrame> empty(30);
  CHECK_THROWS_AS(calibrate_camera(empty, lines, CameraMount<double>{}, camera), CalibrationError);
  CHECK_THROWS_WITH(calibrate_camera(empty, lines, CameraMount<double>{}, camera), Contains("0 of 30 frames"));
  // The head held still on one straight line: its pixels do not fix all four offsets.
  std::vector<LineObservationFrame> one_line;
  std::mt19937 rng(3);
  const std::vector<LineSegment<double>> sideline{{Eigen::Vector2d(-4.5, -2.0), Eigen::Vector2d(4.5, -2.0)}};
  for (int k = 0; k < 60; ++k) {
    LineObservationFrame f;
    f.pose = Pose2d(-1.5, -1.0, 0.0);  // beside the line, looking along it
    f.pixels = sim::line_pixels(sideline, f.pose, head_extrinsics(CameraMount<double>{}, 0.0, 0.0), camera, exact, rng);
    one_line.push_back(f);
  }
  CHECK_THROWS_AS(calibrate_camera(one_line, sideline, CameraMount<double>{}, camera), CalibrationError);
  CHECK_THROWS_WITH(calibrate_camera(one_line, sideline, CameraMount<double>{}, camera), Contains("do not determine"));
  // Bad input names what is wrong.
  auto nan = sweep({}, 30, exact, 2);
  nan[4].head_yaw = NAN;
  CHECK_THROWS_WITH(calibrate_camera(nan, lines, CameraMount<double>{}, camera), Contains("frame 4"));
  CHECK_THROWS_WITH(calibrate_camera(few, {}, CameraMount<double>{}, camera), Contains("no field lines"));
  CameraCalibrationParams bad;
  bad.huber_px = 0;
  CHECK_THROWS_WITH(calibrate_camera(few, lines, CameraMount<double>{}, camera, bad), Contains("huber_px"));
}


TEST_CASE("With body turns per frame, a localization's heading errors do not bias the offsets", "[calibration]") {
  // The frames' poses are off by a heading error of σ 1.5° per frame, as a walking localization's are.
  const SplFieldModel<double> field;
  const auto lines = field_line_segments(field);
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  std::mt19937 rng(8);
  const sim::CameraOffsets o = draw(rng);
  std::vector<LineObservationFrame> frames = sweep(o, 200, {}, 44);
  for (auto& f : frames) f.pose = Pose2d(f.pose.x(), f.pose.y(), f.pose.heading() + 1.5 * kDeg * sim::normal(rng));
  CameraCalibrationParams with;
  with.body_turn.emplace();
  const CameraCalibration c = calibrate_camera(frames, lines, CameraMount<double>{}, camera, with);
  CHECK(std::abs(c.offsets.yaw - o.yaw) < 0.3 * kDeg);
  CHECK(std::abs(c.offsets.pitch - o.pitch) < 0.2 * kDeg);
  CHECK(std::abs(c.offsets.roll - o.roll) < 0.2 * kDeg);
  const CameraCalibration without = calibrate_camera(frames, lines, CameraMount<double>{}, camera);
  CHECK(c.rms_px < without.rms_px);  // the turns explain what the shared offsets cannot
  CameraCalibrationParams bad;
  bad.body_turn.emplace().yaw_sigma = 0;
  CHECK_THROWS_WITH(calibrate_camera(frames, lines, CameraMount<double>{}, camera, bad), Contains("yaw_sigma"));
}

TEST_CASE("With body shifts per frame, a localization's position errors do not bias the pitch and the neck",
          "[calibration]") {
  // Each frame's pose is off along the direction the camera looks (4 cm back from what it sees, σ 2 cm)
  // and by σ 1° in heading: a localization whose error follows its view, which the turns cannot take up
  // (docs/calibration.md, "Frames that are not where they say").
  const SplFieldModel<double> field;
  const auto lines = field_line_segments(field);
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  std::mt19937 rng(12);
  double se_turn[4] = {0, 0, 0, 0}, se_shift[4] = {0, 0, 0, 0};
  const int seeds = 4;
  for (int k = 0; k < seeds; ++k) {
    const sim::CameraOffsets o = draw(rng);
    std::vector<LineObservationFrame> frames = sweep(o, 200, {}, 70 + k);
    for (auto& f : frames) {
      const double view = f.pose.heading() + f.head_yaw, back = -0.04 + 0.02 * sim::normal(rng);
      f.pose = Pose2d(f.pose.x() + back * std::cos(view), f.pose.y() + back * std::sin(view),
                      f.pose.heading() + 1.0 * kDeg * sim::normal(rng));
    }
    CameraCalibrationParams turn;
    turn.body_turn.emplace();
    CameraCalibrationParams shift = turn;
    shift.body_shift.emplace();
    const CameraCalibration a = calibrate_camera(frames, lines, CameraMount<double>{}, camera, turn);
    const CameraCalibration b = calibrate_camera(frames, lines, CameraMount<double>{}, camera, shift);
    CHECK(b.rms_px < a.rms_px);  // the shifts explain what the turns cannot
    const double ea[4] = {a.offsets.yaw - o.yaw, a.offsets.pitch - o.pitch, a.offsets.roll - o.roll,
                          a.offsets.neck_height - o.neck_height};
    const double eb[4] = {b.offsets.yaw - o.yaw, b.offsets.pitch - o.pitch, b.offsets.roll - o.roll,
                          b.offsets.neck_height - o.neck_height};
    for (int i = 0; i < 4; ++i) se_turn[i] += ea[i] * ea[i], se_shift[i] += eb[i] * eb[i];
    INFO("turns only: pitch " << ea[1] / kDeg << "°, neck " << ea[3] * 1000 << " mm; with shifts: pitch "
                              << eb[1] / kDeg << "°, neck " << eb[3] * 1000 << " mm");
    CHECK(b.std.neck_height > 0);
  }
  // The turns alone leave the neck height biased by the shifts' size; the shifts take most of it.
  CHECK(std::sqrt(se_turn[3] / seeds) > 0.01);
  CHECK(std::sqrt(se_shift[3] / seeds) < 0.5 * std::sqrt(se_turn[3] / seeds));
  CHECK(std::sqrt(se_shift[1] / seeds) < 0.2 * kDeg);
  CameraCalibrationParams bad;
  bad.body_shift.emplace().sigma = -1;
  CHECK_THROWS_WITH(calibrate_camera(sweep({}, 30, {}, 3), lines, CameraMount<double>{}, camera, bad),
                    Contains("body_shift.sigma"));
}

TEST_CASE("A camera pitched far from its nominal mount is found by the initial search", "[calibration]") {
  // 7° further down and 3° to the right: from the nominal mount the far line pixels' ground points lie
  // metres off or past the range, and the iterated closest line settles on a wrong association.
  const SplFieldModel<double> field;
  const auto lines = field_line_segments(field);
  const PinholeCamerad camera = PinholeCamerad::nao_v4(160, 120);
  sim::CameraOffsets o;
  o.yaw = -3 * kDeg;
  o.pitch = 7 * kDeg;
  o.roll = 1 * kDeg;
  o.neck_height = 0.006;
  const std::vector<LineObservationFrame> frames = sweep(o, 200, {}, 61);
  const CameraCalibration c = calibrate_camera(frames, lines, CameraMount<double>{}, camera);
  CHECK(std::abs(c.offsets.yaw - o.yaw) < 0.1 * kDeg);
  CHECK(std::abs(c.offsets.pitch - o.pitch) < 0.1 * kDeg);
  CHECK(std::abs(c.offsets.roll - o.roll) < 0.1 * kDeg);
  CHECK(std::abs(c.offsets.neck_height - o.neck_height) < 0.002);
  CameraCalibrationParams nominal_start;
  nominal_start.initial_search.reset();
  const CameraCalibration from_nominal = calibrate_camera(frames, lines, CameraMount<double>{}, camera, nominal_start);
  INFO("from the nominal mount: pitch " << from_nominal.offsets.pitch / kDeg << "°, yaw "
                                        << from_nominal.offsets.yaw / kDeg << "°, RMS " << from_nominal.rms_px << " px");
  CHECK(std::abs(from_nominal.offsets.pitch - o.pitch) > 0.5 * kDeg);
  CHECK(c.rms_px < from_nominal.rms_px);

  CameraCalibrationParams bad;
  bad.initial_search->step = 0;
  CHECK_THROWS_WITH(calibrate_camera(frames, lines, CameraMount<double>{}, camera, bad), Contains("initial_search.step"));
  bad = {};
  bad.initial_search->pitch_range = 0.6;
  CHECK_THROWS_WITH(calibrate_camera(frames, lines, CameraMount<double>{}, camera, bad),
                    Contains("initial_search.pitch_range"));
  bad = {};
  bad.initial_search->max_frames = 0;
  CHECK_THROWS_WITH(calibrate_camera(frames, lines, CameraMount<double>{}, camera, bad),
                    Contains("initial_search.max_frames"));
}
