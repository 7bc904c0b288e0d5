#include "analysis/refine.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "reorient/geometry/angle.hpp"

namespace reorient::analysis {

namespace {

constexpr int kMaxRounds = 8;
/// Matches per solve, shared by all isometries of the estimate: enough to average out noise, few enough
/// that a D_12 estimate (23 isometries) refines in milliseconds.
constexpr std::size_t kMatchBudget = 3000;

/// Residual P (T(p) − q) of one correspondence; P projects onto the constrained directions.
struct RotationMatch {
  RotationMatch(const Eigen::Vector2d& p, const NearestGeometry::Match& m, double angle)
      : p_(p), q_(m.point), proj_(m.projection), c_(std::cos(angle)), s_(std::sin(angle)) {}
  template <class T>
  bool operator()(const T* center, T* r) const {
    const T dx = T(p_.x()) - center[0], dy = T(p_.y()) - center[1];
    const T ex = T(c_) * dx - T(s_) * dy + center[0] - T(q_.x());
    const T ey = T(s_) * dx + T(c_) * dy + center[1] - T(q_.y());
    r[0] = T(proj_(0, 0)) * ex + T(proj_(0, 1)) * ey;
    r[1] = T(proj_(1, 0)) * ex + T(proj_(1, 1)) * ey;
    return true;
  }
  Eigen::Vector2d p_, q_;
  Eigen::Matrix2d proj_;
  double c_, s_;
};

struct ReflectionMatch {
  ReflectionMatch(const Eigen::Vector2d& p, const NearestGeometry::Match& m)
      : p_(p), q_(m.point), proj_(m.projection) {}
  template <class T>
  bool operator()(const T* center, const T* angle, T* r) const {
    using std::cos;
    using std::sin;
    const T c = cos(T(2) * angle[0]), s = sin(T(2) * angle[0]);
    const T dx = T(p_.x()) - center[0], dy = T(p_.y()) - center[1];
    const T ex = c * dx + s * dy + center[0] - T(q_.x());
    const T ey = s * dx - c * dy + center[1] - T(q_.y());
    r[0] = T(proj_(0, 0)) * ex + T(proj_(0, 1)) * ey;
    r[1] = T(proj_(1, 0)) * ex + T(proj_(1, 1)) * ey;
    return true;
  }
  Eigen::Vector2d p_, q_;
  Eigen::Matrix2d proj_;
};

/// ρ(s) = τ²·(s/τ²)⁴, i.e. the 8th power of the residual: dominated by the largest residuals.
class PowerLoss : public ceres::LossFunction {
 public:
  explicit PowerLoss(double scale) : inv_(1.0 / (scale * scale)), scale2_(scale * scale) {}
  void Evaluate(double s, double rho[3]) const override {
    const double u = s * inv_;
    rho[0] = scale2_ * u * u * u * u;
    rho[1] = 4 * u * u * u;
    rho[2] = 12 * u * u * inv_;
  }

 private:
  double inv_, scale2_;
};

constexpr std::size_t kWorstPerIsometry = 200;

/// Indices of the samples to match under isometry t: a stride for least squares, the worst for minimax.
std::vector<std::size_t> matched_samples(const NearestGeometry& nearest, const PlaneIsometry& t, std::size_t stride,
                                         Objective objective) {
  const auto& samples = nearest.geometry().samples;
  std::vector<std::size_t> out;
  if (objective == Objective::LeastSquares) {
    for (std::size_t i = 0; i < samples.size(); i += stride) out.push_back(i);
    return out;
  }
  std::vector<std::pair<double, std::size_t>> d;
  d.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector2d tp = t(samples[i].p);
    d.emplace_back(nearest.distance(samples[i].label, tp), i);
  }
  const std::size_t k = std::min(kWorstPerIsometry, d.size());
  std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(k), d.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  for (std::size_t j = 0; j < k; ++j) out.push_back(d[j].second);
  return out;
}

}  // namespace

std::vector<PlaneIsometry> isometries(const SymmetryEstimate& e) {
  std::vector<PlaneIsometry> out;
  for (int m = 1; m < e.order; ++m) out.push_back(PlaneIsometry::rotation(e.center, 2 * pi_v<double> * m / e.order));
  for (double b : e.mirror_angles) out.push_back(PlaneIsometry::reflection(e.center, b));
  return out;
}

SymmetryEstimate refine(const NearestGeometry& nearest, SymmetryEstimate estimate, double tolerance,
                        double match_radius, Objective objective, Matches matches) {
  const auto& samples = nearest.geometry().samples;
  const int rotations = estimate.order - 1;
  const std::size_t count = static_cast<std::size_t>(rotations) + estimate.mirror_angles.size();
  if (samples.empty() || count == 0) return estimate;
  const std::size_t per_isometry = std::max<std::size_t>(64, kMatchBudget / count);
  const std::size_t stride = std::max<std::size_t>(1, samples.size() / per_isometry);
  // Samples are stored along the drawing (after a random prefix), so a stride picks a subset spread over
  // the whole map.
  std::unique_ptr<ceres::LossFunction> loss;
  if (objective == Objective::LeastSquares) loss = std::make_unique<ceres::HuberLoss>(tolerance);
  else loss = std::make_unique<PowerLoss>(tolerance);

  const bool cells = matches == Matches::OccupiedCells && nearest.measures_cells();
  for (int round = 0; round < kMaxRounds; ++round) {
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    double center[2] = {estimate.center.x(), estimate.center.y()};
    std::vector<double> angles = estimate.mirror_angles;
    problem.AddParameterBlock(center, 2);
    for (double& a : angles) problem.AddParameterBlock(&a, 1);
    int matched = 0;
    const std::vector<PlaneIsometry> current = isometries(estimate);
    for (std::size_t k = 0; k < current.size(); ++k) {
      for (std::size_t i : matched_samples(nearest, current[k], stride, objective)) {
        const Eigen::Vector2d tp = current[k](samples[i].p);
        const NearestGeometry::Match m = cells ? nearest.closest_cell_match(tp) : nearest.closest_match(samples[i].label, tp);
        if ((m.point - tp).norm() > match_radius) continue;
        if (static_cast<int>(k) < rotations) {
          const double alpha = 2 * pi_v<double> * static_cast<double>(k + 1) / estimate.order;
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<RotationMatch, 2, 2>(new RotationMatch(samples[i].p, m, alpha)), loss.get(),
              center);
        } else {
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<ReflectionMatch, 2, 2, 1>(new ReflectionMatch(samples[i].p, m)), loss.get(),
              center, &angles[k - static_cast<std::size_t>(rotations)]);
        }
        ++matched;
      }
    }
    if (matched == 0) break;
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 20;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!summary.IsSolutionUsable()) break;
    const Eigen::Vector2d moved = Eigen::Vector2d(center[0], center[1]) - estimate.center;
    double turned = 0;
    for (std::size_t j = 0; j < angles.size(); ++j) {
      turned = std::max(turned, std::abs(std::remainder(angles[j] - estimate.mirror_angles[j], pi_v<double>)));
      angles[j] = wrap_angle_positive(angles[j]);
      if (angles[j] >= pi_v<double>) angles[j] -= pi_v<double>;
    }
    estimate.center += moved;
    estimate.mirror_angles = angles;
    // Converged when the correspondences can no longer change noticeably.
    if (moved.norm() < 1e-4 * tolerance && turned * nearest.geometry().radius < 1e-4 * tolerance) break;
  }
  return estimate;
}

}  // namespace reorient::analysis
