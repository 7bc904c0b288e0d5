// The levels of the simulated conditions; each figure and its source: docs/simulator.md, "Conditions".
#include "reorient/sim/conditions.hpp"

#include <cmath>
#include <random>

#include "reorient/sim/random_draws.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient::sim {

namespace {

ConditionLevels realistic() {
  ConditionLevels l;
  l.camera_yaw_deg = 1.0;
  l.camera_pitch_deg = 2.6;
  l.camera_roll_deg = 0.65;
  l.neck_height_m = 0.005;
  l.torso_pitch_deg = 3.4;
  l.torso_roll_deg = 1.1;
  l.camera_bob_m = 0.005;
  l.step_period_s = 0.25;
  l.head_reading_sigma_deg = 0.1;
  l.head_reading_latency_s = 0.036;
  CameraResponseParams c;
  AutoExposureParams ae;
  ae.tau_s = 0.4;
  c.auto_exposure = ae;
  c.auto_white_balance = AutoWhiteBalanceParams{};
  c.vignetting = VignettingParams{0.25};
  c.sensor_noise = SensorNoiseParams{1.5, 0.05};
  c.motion_blur = MotionBlurParams{0.010};
  LensDistortionParams lens;
  lens.k1 = 0.00365;
  lens.k2 = -0.418;
  lens.k3 = 1.034;
  c.lens_distortion = lens;
  l.camera = c;
  l.light_drift = 0.2;
  l.light_gradient = 0.3;
  l.crowd = CrowdParams{};  // 6–8 people, 1.72 ± 0.095 m
  l.field_robots = FieldRobotsParams{};  // 3–5 NAOs walking 0.1–0.3 m/s
  l.percept_pitch_deg = 2.3;
  l.percept_roll_deg = 1.1;
  l.percept_pitch_walking_deg = 3.4;
  l.percept_roll_walking_deg = 1.1;
  l.percept_miss = 0.2;
  l.percept_false_positive = 0.05;
  l.observe_after_command_s = 60;
  return l;
}

ConditionLevels harsh() {
  ConditionLevels l = realistic();
  l.camera_yaw_deg *= 2;
  l.camera_pitch_deg *= 2;
  l.camera_roll_deg *= 2;
  l.neck_height_m *= 2;
  l.torso_pitch_deg *= 2;
  l.torso_roll_deg *= 2;
  l.camera_bob_m *= 2;
  l.head_reading_sigma_deg *= 2;
  l.head_reading_latency_s *= 2;
  CameraResponseParams& c = *l.camera;
  c.vignetting->strength = 0.5;
  c.sensor_noise->read_sigma *= 2;
  c.sensor_noise->shot_gain *= 4;  // σ doubles
  c.motion_blur->exposure_time_s *= 2;
  c.lens_distortion->k1 *= 2;
  c.lens_distortion->k2 *= 2;
  c.lens_distortion->k3 *= 2;
  c.auto_exposure->tau_s *= 2;
  c.auto_white_balance->tau_s *= 2;
  l.light_drift = 0.4;
  l.light_gradient = 0.6;
  l.crowd->count_min = 12;
  l.crowd->count_max = 16;
  l.field_robots->count_min = 7;
  l.field_robots->count_max = 9;
  l.percept_pitch_deg *= 2;
  l.percept_roll_deg *= 2;
  l.percept_pitch_walking_deg *= 2;
  l.percept_roll_walking_deg *= 2;
  l.percept_miss = 0.4;
  l.percept_false_positive = 0.1;
  return l;
}

}  // namespace

ConditionLevels ConditionLevels::of(Conditions c) {
  switch (c) {
    case Conditions::ideal: return ConditionLevels{};
    case Conditions::realistic: return realistic();
    case Conditions::harsh: return harsh();
  }
  return ConditionLevels{};
}

ConditionLevels ConditionLevels::without(ConditionPart part) const {
  const ConditionLevels ideal;
  ConditionLevels l = *this;
  switch (part) {
    case ConditionPart::camera_offsets:
      l.camera_yaw_deg = l.camera_pitch_deg = l.camera_roll_deg = l.neck_height_m = 0;
      break;
    case ConditionPart::body_motion: l.torso_pitch_deg = l.torso_roll_deg = l.camera_bob_m = 0; break;
    case ConditionPart::head_readings: l.head_reading_sigma_deg = l.head_reading_latency_s = 0; break;
    case ConditionPart::camera_response:
      if (l.camera) {
        l.camera->auto_exposure.reset();
        l.camera->auto_white_balance.reset();
        l.camera->vignetting.reset();
        l.camera->motion_blur.reset();
      }
      break;
    case ConditionPart::lens:
      if (l.camera) l.camera->lens_distortion.reset();
      break;
    case ConditionPart::light: l.light_drift = l.light_gradient = 0; break;
    case ConditionPart::crowd: l.crowd.reset(); break;
    case ConditionPart::field_robots: l.field_robots.reset(); break;
    case ConditionPart::percept_residual:
      l.percept_pitch_deg = l.percept_roll_deg = l.percept_pitch_walking_deg = l.percept_roll_walking_deg = 0;
      break;
    case ConditionPart::percept_errors:
      l.percept_miss = ideal.percept_miss;
      l.percept_false_positive = ideal.percept_false_positive;
      break;
  }
  return l;
}

double ConditionLevels::drift_exposure(double t, double phase) const {
  return 1 + light_drift * std::sin(2 * pi_v<double> * t / light_drift_period_s + phase);
}

CameraOffsets draw_camera_offsets(const ConditionLevels& l, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const double deg = pi_v<double> / 180;
  CameraOffsets o;
  o.yaw = l.camera_yaw_deg * deg * normal(rng);
  o.pitch = l.camera_pitch_deg * deg * normal(rng);
  o.roll = l.camera_roll_deg * deg * normal(rng);
  o.neck_height = l.neck_height_m * normal(rng);
  return o;
}

}  // namespace reorient::sim
