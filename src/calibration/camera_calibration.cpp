#include "reorient/calibration/camera_calibration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>

#include "reorient/geometry/angle.hpp"

namespace reorient::calibration {

namespace {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;

/// The offsets x = (yaw, pitch, roll, neck height) as a struct.
MountOffsets offsets_of(const double* x) { return MountOffsets{x[0], x[1], x[2], x[3]}; }

/// A turn by `a` about `axis` (0: x, 1: y, 2: z), for doubles and Ceres' jets alike.
template <class T>
Eigen::Matrix<T, 3, 3> turn(int axis, const T& a) {
  return Eigen::AngleAxis<T>(a, Eigen::Matrix<T, 3, 1>::Unit(axis)).toRotationMatrix();
}

/// A frame's body b = (yaw, pitch, roll, x, y): turned about the robot's ground point, then shifted on the
/// ground by (x, y) in the robot frame (BodyTurnParams, BodyShiftParams).
using Body = std::array<double, 5>;

/// The turn of the body b = (yaw, pitch, roll, …).
template <class T>
Eigen::Matrix<T, 3, 3> body_turn(const T* b) {
  return turn(2, b[0]) * turn(1, b[1]) * turn(0, b[2]);
}

/// One line pixel: its signed image distance to its field line, the line projected through the camera
/// of the offset mount (head_extrinsics() written out for automatic differentiation). The line is given
/// by two ground points on it near the pixel's own ground point, in the robot frame.
struct LinePixelResidual {
  Vector2 pixel;
  Eigen::Matrix3d head;     // Rz(head yaw) · Ry(head pitch)
  Vector3 joint_to_camera;  // head · (forward, 0, up)
  CameraMount<double> nominal;
  Vector3 q1, q2;           // on the line, robot frame, z = 0
  double fx, fy, ox, oy;

  /// x: the offsets; b: this frame's body (Body).
  template <class T>
  bool operator()(const T* x, const T* b, T* residual) const {
    using M3 = Eigen::Matrix<T, 3, 3>;
    using V3 = Eigen::Matrix<T, 3, 1>;
    const M3 body = body_turn(b);
    const M3 r = body * head.cast<T>() * turn(1, T(nominal.camera_pitch) + x[1]) *
                 CameraExtrinsicsd::optical_axes().cast<T>() * turn(1, -(T(nominal.camera_yaw) + x[0])) *
                 turn(2, T(nominal.camera_roll) + x[2]);
    const V3 c = body * (V3(T(0), T(0), T(nominal.neck_height) + x[3]) + joint_to_camera.cast<T>()) + V3(b[3], b[4], T(0));
    const auto project = [&](const Vector3& q, T& u, T& v) {
      const V3 p = r.transpose() * (q.cast<T>() - c);
      u = T(fx) * p.x() / p.z() + T(ox);
      v = T(fy) * p.y() / p.z() + T(oy);
    };
    T u1, v1, u2, v2;
    project(q1, u1, v1);
    project(q2, u2, v2);
    const T du = u2 - u1, dv = v2 - v1;
    residual[0] = (du * (T(pixel.y()) - v1) - dv * (T(pixel.x()) - u1)) / ceres::sqrt(du * du + dv * dv);
    return true;
  }
};

/// The prior of a frame's body: zero mean, σ per component (a component held at zero is not in it).
struct BodyPrior {
  std::array<double, 5> sigma;
  template <class T>
  bool operator()(const T* b, T* residual) const {
    for (int k = 0; k < 5; ++k) residual[k] = b[k] / T(sigma[k]);
    return true;
  }
};

/// The neck height's offset under a zero-mean prior (NeckHeightPrior), in the units the line residuals'
/// Huber loss treats as one standard deviation.
struct NeckHeightResidual {
  double sigma;
  template <class T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = x[3] / T(sigma);
    return true;
  }
};

struct Association {
  std::size_t frame;
  Vector2 pixel;
  Vector3 q1, q2;  // robot frame
  double distance_px;
};

/// The camera of a frame: the mount's on the head, the body b (Body).
CameraExtrinsicsd frame_camera(const CameraMount<double>& mount, const LineObservationFrame& fr, const double* b) {
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.linear() = body_turn(b);
  body.translation() = Vector3(b[3], b[4], 0.0);
  return CameraExtrinsicsd(body * head_extrinsics(mount, fr.head_yaw, fr.head_pitch).camera_to_robot());
}

/// The pixels of every `stride`-th frame on their nearest lines under the offsets x and the body turns.
std::vector<Association> associate(const std::vector<LineObservationFrame>& frames,
                                   const std::vector<LineSegment<double>>& lines, const CameraMount<double>& mount,
                                   const std::vector<Body>& body, const PinholeCamerad& camera,
                                   const CameraCalibrationParams& p, std::size_t stride = 1) {
  std::vector<Association> out;
  for (std::size_t f = 0; f < frames.size(); f += stride) {
    const LineObservationFrame& fr = frames[f];
    const CameraExtrinsicsd ext = frame_camera(mount, fr, body[f].data());
    const Vector3 c = ext.center_in_robot();
    for (const Vector2& px : fr.pixels) {
      const Vector3 d = ext.camera_to_robot().linear() * camera.ray(px);
      if (d.z() >= -1e-6) continue;
      const Vector3 g = c - c.z() / d.z() * d;
      if ((g - c).head<2>().norm() > p.max_range_m) continue;
      const Vector2 w = fr.pose * Vector2(g.x(), g.y());
      const LineSegment<double>* best = nullptr;
      double best_d = 0;
      for (const auto& s : lines) {
        const double dist = distance_to_segment(w, s);
        if (!best || dist < best_d) best = &s, best_d = dist;
      }
      // Two points on the line either side of the pixel's foot, 0.3 m apart along it: the line as the
      // camera sees it there.
      const Vector2 dir = (best->b - best->a).normalized();
      const Vector2 foot = best->a + dir * dir.dot(w - best->a);
      const Vector2 r1 = fr.pose.inverse() * (foot - 0.15 * dir), r2 = fr.pose.inverse() * (foot + 0.15 * dir);
      const Vector3 q1(r1.x(), r1.y(), 0.0), q2(r2.x(), r2.y(), 0.0);
      const auto a = camera.project(ext.robot_to_camera() * q1), b = camera.project(ext.robot_to_camera() * q2);
      if (!a || !b || (*b - *a).norm() < 1e-6) continue;
      const Vector2 e = (*b - *a).normalized();
      const double dist_px = std::abs(e.x() * (px.y() - a->y()) - e.y() * (px.x() - a->x()));
      if (dist_px > p.max_association_px) continue;
      out.push_back({f, px, q1, q2, dist_px});
    }
  }
  return out;
}

/// The start of the local solve (InitialSearchParams): the (yaw, pitch) offsets of the grid with the
/// least truncated cost Σ min(d, max_association_px)² over the line pixels of about max_frames frames
/// spread over the recording, a pixel whose ray misses the ground or the range counting the bound; the
/// bodies stand turned by `body`. Ties keep the first point visited (the nominal mount comes first).
std::array<double, 2> initial_offsets(const std::vector<LineObservationFrame>& frames,
                                      const std::vector<LineSegment<double>>& lines, const CameraMount<double>& nominal,
                                      const std::vector<Body>& body, const PinholeCamerad& camera,
                                      const CameraCalibrationParams& p) {
  const InitialSearchParams& s = *p.initial_search;
  const std::size_t stride = std::max<std::size_t>(1, frames.size() / static_cast<std::size_t>(s.max_frames));
  std::size_t pixels = 0;
  for (std::size_t f = 0; f < frames.size(); f += stride) pixels += frames[f].pixels.size();
  const double bound = p.max_association_px * p.max_association_px;
  // Grid offsets in the order 0, +1, −1, +2, −2, … steps: nearest the nominal mount first.
  const auto grid = [&](double range) {
    std::vector<double> v{0.0};
    for (int k = 1; k * s.step <= range * (1 + 1e-12); ++k) {
      v.push_back(k * s.step);
      v.push_back(-k * s.step);
    }
    return v;
  };
  std::array<double, 2> best{0.0, 0.0};
  double best_cost = INFINITY;
  for (const double pitch : grid(s.pitch_range))
    for (const double yaw : grid(s.yaw_range)) {
      const std::vector<Association> a =
          associate(frames, lines, offset_mount(nominal, MountOffsets{yaw, pitch, 0.0, 0.0}), body, camera, p, stride);
      double cost = bound * double(pixels - a.size());
      for (const Association& x : a) cost += x.distance_px * x.distance_px;
      if (cost < best_cost) best_cost = cost, best = {yaw, pitch};
    }
  return best;
}

}  // namespace

void CameraCalibrationParams::validate() const {
  using std::isfinite;
  REORIENT_CHECK(isfinite(huber_px) && huber_px > 0, "CameraCalibrationParams: huber_px must be > 0, got ", huber_px);
  REORIENT_CHECK(isfinite(max_association_px) && max_association_px > 0,
                 "CameraCalibrationParams: max_association_px must be > 0, got ", max_association_px);
  REORIENT_CHECK(isfinite(max_range_m) && max_range_m > 0, "CameraCalibrationParams: max_range_m must be > 0 m, got ",
                 max_range_m);
  REORIENT_CHECK(association_rounds >= 1, "CameraCalibrationParams: association_rounds must be >= 1, got ",
                 association_rounds);
  REORIENT_CHECK(min_frames >= 1, "CameraCalibrationParams: min_frames must be >= 1, got ", min_frames);
  REORIENT_CHECK(min_points >= 1, "CameraCalibrationParams: min_points must be >= 1, got ", min_points);
  REORIENT_CHECK(isfinite(max_std) && max_std > 0, "CameraCalibrationParams: max_std must be > 0, got ", max_std);
  if (body_turn) {
    REORIENT_CHECK(isfinite(body_turn->yaw_sigma) && body_turn->yaw_sigma > 0,
                   "CameraCalibrationParams: body_turn.yaw_sigma must be > 0 rad, got ", body_turn->yaw_sigma);
    REORIENT_CHECK(isfinite(body_turn->tilt_sigma) && body_turn->tilt_sigma > 0,
                   "CameraCalibrationParams: body_turn.tilt_sigma must be > 0 rad, got ", body_turn->tilt_sigma);
  }
  if (initial_search) {
    const InitialSearchParams& s = *initial_search;
    REORIENT_CHECK(isfinite(s.yaw_range) && s.yaw_range >= 0 && s.yaw_range < 0.5,
                   "CameraCalibrationParams: initial_search.yaw_range must be in [0, 0.5) rad, got ", s.yaw_range);
    REORIENT_CHECK(isfinite(s.pitch_range) && s.pitch_range >= 0 && s.pitch_range < 0.5,
                   "CameraCalibrationParams: initial_search.pitch_range must be in [0, 0.5) rad, got ", s.pitch_range);
    REORIENT_CHECK(isfinite(s.step) && s.step > 1e-4, "CameraCalibrationParams: initial_search.step must be > 1e-4 rad, got ",
                   s.step);
    REORIENT_CHECK(s.max_frames >= 1, "CameraCalibrationParams: initial_search.max_frames must be >= 1, got ",
                   s.max_frames);
  }
  if (body_shift)
    REORIENT_CHECK(isfinite(body_shift->sigma) && body_shift->sigma > 0,
                   "CameraCalibrationParams: body_shift.sigma must be > 0 m, got ", body_shift->sigma);
  if (neck_height_prior)
    REORIENT_CHECK(isfinite(neck_height_prior->sigma) && neck_height_prior->sigma > 0,
                   "CameraCalibrationParams: neck_height_prior.sigma must be > 0 m, got ", neck_height_prior->sigma);
}

std::vector<LineSegment<double>> field_line_segments(const SplFieldModel<double>& field, int circle_segments) {
  REORIENT_CHECK(circle_segments >= 3, "field_line_segments: circle_segments must be >= 3, got ", circle_segments);
  std::vector<LineSegment<double>> out = field.lines();
  const Circle<double>& c = field.center_circle();
  for (int k = 0; k < circle_segments; ++k) {
    const double a0 = 2 * pi_v<double> * k / circle_segments, a1 = 2 * pi_v<double> * (k + 1) / circle_segments;
    out.push_back({c.center + c.radius * Vector2(std::cos(a0), std::sin(a0)),
                   c.center + c.radius * Vector2(std::cos(a1), std::sin(a1))});
  }
  return out;
}

CameraCalibration calibrate_camera(const std::vector<LineObservationFrame>& frames,
                                   const std::vector<LineSegment<double>>& lines, const CameraMount<double>& nominal,
                                   const PinholeCamerad& camera, const CameraCalibrationParams& params) {
  params.validate();
  nominal.validate();
  REORIENT_CHECK(!lines.empty(), "calibrate_camera: no field lines given");
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& fr = frames[f];
    REORIENT_CHECK(std::isfinite(fr.head_yaw) && std::isfinite(fr.head_pitch), "calibrate_camera: frame ", f,
                   ": head joints must be finite, got ", fr.head_yaw, " and ", fr.head_pitch);
    for (const auto& px : fr.pixels)
      REORIENT_CHECK(px.allFinite(), "calibrate_camera: frame ", f, ": a line pixel is not finite");
  }
  int with_pixels = 0;
  for (const auto& fr : frames) with_pixels += fr.pixels.empty() ? 0 : 1;
  if (with_pixels < params.min_frames) {
    std::ostringstream m;
    m << "calibrate_camera: " << with_pixels << " of " << frames.size()
      << " frames have line observations, at least " << params.min_frames << " needed";
    throw CalibrationError(m.str());
  }

  double x[4] = {0, 0, 0, 0};
  std::vector<Body> body(frames.size(), Body{});
  if (params.initial_search) {
    const std::array<double, 2> start = initial_offsets(frames, lines, nominal, body, camera, params);
    x[0] = start[0];
    x[1] = start[1];
  }
  std::vector<Association> assoc;
  ceres::Solver::Summary summary;
  for (int round = 0; round < params.association_rounds; ++round) {
    assoc = associate(frames, lines, offset_mount(nominal, offsets_of(x)), body, camera, params);
    if (static_cast<int>(assoc.size()) < params.min_points) {
      std::ostringstream m;
      m << "calibrate_camera: " << assoc.size() << " line pixels lie within " << params.max_association_px
        << " px of a field line, at least " << params.min_points << " needed";
      throw CalibrationError(m.str());
    }
    ceres::Problem problem;
    for (const Association& a : assoc) {
      const LineObservationFrame& fr = frames[a.frame];
      const Eigen::Matrix3d head = turn(2, fr.head_yaw) * turn(1, fr.head_pitch);
      auto* cost = new ceres::AutoDiffCostFunction<LinePixelResidual, 1, 4, 5>(new LinePixelResidual{
          a.pixel, head, head * Vector3(nominal.forward, 0, nominal.up), nominal, a.q1, a.q2, camera.fx(), camera.fy(),
          camera.ox(), camera.oy()});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(params.huber_px), x, body[a.frame].data());
    }
    if (params.neck_height_prior)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<NeckHeightResidual, 1, 4>(
                                   new NeckHeightResidual{params.neck_height_prior->sigma}),
                               nullptr, x);
    // The bodies: their turns and shifts free under their priors where the frames may move
    // (BodyTurnParams, BodyShiftParams), the rest held at 0.
    std::vector<bool> in_problem(frames.size(), false);
    for (const Association& a : assoc) in_problem[a.frame] = true;
    std::vector<int> held;
    if (!params.body_turn) held.insert(held.end(), {0, 1, 2});
    if (!params.body_shift) held.insert(held.end(), {3, 4});
    const bool moves = held.size() < 5;
    BodyPrior prior{{1, 1, 1, 1, 1}};
    if (params.body_turn)
      prior.sigma[0] = params.body_turn->yaw_sigma, prior.sigma[1] = prior.sigma[2] = params.body_turn->tilt_sigma;
    if (params.body_shift) prior.sigma[3] = prior.sigma[4] = params.body_shift->sigma;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      if (!in_problem[f]) continue;
      if (!moves) {
        problem.SetParameterBlockConstant(body[f].data());
        continue;
      }
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BodyPrior, 5, 5>(new BodyPrior{prior}), nullptr,
                               body[f].data());
      if (!held.empty()) problem.SetManifold(body[f].data(), new ceres::SubsetManifold(5, held));
    }
    ceres::Solver::Options options;
    options.linear_solver_type = moves ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
    options.max_num_iterations = 50;
    ceres::Solve(options, &problem, &summary);
    if (summary.termination_type != ceres::CONVERGENCE)
      throw CalibrationError("calibrate_camera: the solve did not converge: " + summary.BriefReport());

    if (round + 1 < params.association_rounds) continue;
    ceres::Covariance::Options co;
    co.algorithm_type = moves ? ceres::SPARSE_QR : ceres::DENSE_SVD;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> blocks{{x, x}};
    double cov[16];
    const bool ok = covariance.Compute(blocks, &problem) && covariance.GetCovarianceBlock(x, x, cov);
    CameraCalibration out;
    out.offsets = offsets_of(x);
    out.mount = offset_mount(nominal, out.offsets);
    out.points_used = static_cast<int>(assoc.size());
    for (bool u : in_problem) out.frames_used += u ? 1 : 0;
    out.summary = summary.BriefReport();
    // The final residuals, re-evaluated without the loss on the association of the solution.
    const std::vector<Association> last = associate(frames, lines, out.mount, body, camera, params);
    double sq = 0;
    for (const Association& a : last) sq += a.distance_px * a.distance_px;
    out.rms_px = std::sqrt(sq / double(std::max<std::size_t>(1, last.size())));
    double stds[4];
    for (int k = 0; k < 4; ++k) stds[k] = ok ? std::sqrt(std::max(0.0, cov[5 * k])) : INFINITY;
    out.std = offsets_of(stds);
    const char* names[4] = {"camera yaw", "camera pitch", "camera roll", "neck height"};
    for (int k = 0; k < 4; ++k)
      if (!(stds[k] <= params.max_std)) {
        std::ostringstream m;
        m << "calibrate_camera: the " << out.frames_used << " usable frames (" << out.points_used
          << " line pixels) do not determine the " << names[k] << " (standard deviation " << stds[k]
          << "): the views show too few differently oriented lines";
        throw CalibrationError(m.str());
      }
    return out;
  }
  throw CalibrationError("calibrate_camera: no solve ran");
}

}  // namespace reorient::calibration
