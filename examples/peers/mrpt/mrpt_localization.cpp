#include "mrpt_localization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <mrpt/math/TPose2D.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/random/RandomGenerators.h>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient::peers {

namespace {

constexpr double kTwoPi = 2 * pi_v<double>;

mrpt::math::TPose2D to_mrpt(const Pose2d& p) { return {p.translation().x(), p.translation().y(), p.heading()}; }
Pose2d from_mrpt(const mrpt::math::TPose2D& p) { return Pose2d(p.x, p.y, p.phi); }

}  // namespace

std::shared_ptr<mrpt::maps::COccupancyGridMap2D> field_line_grid(const SplFieldModel<double>& field,
                                                                 const MrptLocalizationParams& p) {
  REORIENT_CHECK(p.grid_resolution_m > 0 && p.grid_resolution_m <= 0.2, "MrptLocalizationParams: grid_resolution_m ",
                 "must be in (0, 0.2], got ", p.grid_resolution_m);
  const Eigen::Vector2d half = field.carpet_half_extent();
  auto grid = std::make_shared<mrpt::maps::COccupancyGridMap2D>(
      static_cast<float>(-half.x()), static_cast<float>(half.x()), static_cast<float>(-half.y()),
      static_cast<float>(half.y()), static_cast<float>(p.grid_resolution_m));
  grid->fill(1.0f);  // 1 = free in MRPT's convention
  const double reach = std::max(p.line_width_m, p.grid_resolution_m) / 2;
  for (unsigned cy = 0; cy < grid->getSizeY(); ++cy)
    for (unsigned cx = 0; cx < grid->getSizeX(); ++cx) {
      const Eigen::Vector2d c(grid->idx2x(cx), grid->idx2y(cy));
      if (field.distance_to_nearest_line(c) <= reach) grid->setCell(static_cast<int>(cx), static_cast<int>(cy), 0.0f);
    }
  auto& lf = grid->likelihoodOptions;
  lf.likelihoodMethod = mrpt::maps::COccupancyGridMap2D::lmLikelihoodField_Thrun;
  lf.LF_stdHit = static_cast<float>(p.hit_sigma_m);
  lf.LF_zHit = 0.95f;
  lf.LF_zRandom = 0.05f;
  lf.LF_maxRange = static_cast<float>(p.scan_max_range_m);
  lf.LF_decimation = 1;  // every line point (the default, 5, is for laser scans of hundreds of rays)
  lf.LF_maxCorrsDistance = 0.5f;
  lf.enableLikelihoodCache = true;
  return grid;
}

mrpt::obs::CObservation2DRangeScan::Ptr line_points_as_scan(const SplPercepts<double>& z,
                                                            const MrptLocalizationParams& p) {
  const int n = p.scan_rays;
  REORIENT_CHECK(n >= 8, "MrptLocalizationParams: scan_rays must be >= 8, got ", n);
  auto scan = mrpt::obs::CObservation2DRangeScan::Create();
  // MRPT's ray i looks at −aperture/2 + i·aperture/(n−1): this aperture puts the rays 2π/n apart.
  scan->aperture = static_cast<float>(kTwoPi * (n - 1) / n);
  scan->rightToLeft = true;
  scan->maxRange = static_cast<float>(p.scan_max_range_m);
  scan->sensorPose = mrpt::poses::CPose3D();
  scan->resizeScan(static_cast<std::size_t>(n));
  std::vector<float> range(static_cast<std::size_t>(n), std::numeric_limits<float>::infinity());
  const double first = -scan->aperture / 2, step = kTwoPi / n;
  for (const auto& lp : z.line_points) {
    const double r = lp.position.norm();
    if (!(r > 0) || r >= p.scan_max_range_m) continue;
    const double bearing = std::atan2(lp.position.y(), lp.position.x());
    long i = std::lround((bearing - first) / step) % n;
    if (i < 0) i += n;
    range[static_cast<std::size_t>(i)] = std::min(range[static_cast<std::size_t>(i)], static_cast<float>(r));
  }
  for (int i = 0; i < n; ++i) {
    const float r = range[static_cast<std::size_t>(i)];
    const bool valid = std::isfinite(r);
    scan->setScanRange(static_cast<std::size_t>(i), valid ? r : scan->maxRange);
    scan->setScanRangeValidity(static_cast<std::size_t>(i), valid);
  }
  return scan;
}

MrptLocalization::MrptLocalization(std::shared_ptr<mrpt::maps::COccupancyGridMap2D> grid,
                                   const MrptLocalizationParams& p, std::uint32_t seed)
    : grid_(std::move(grid)), params_(p), pdf_(p.particles) {
  REORIENT_CHECK(grid_ != nullptr, "MrptLocalization: no grid");
  REORIENT_CHECK(p.particles >= 1, "MrptLocalizationParams: particles must be >= 1");
  mrpt::random::getRandomGenerator().randomize(seed);
  pdf_.options.metricMap = grid_;
  pf_.m_options.PF_algorithm = mrpt::bayes::CParticleFilter::pfStandardProposal;
  pf_.m_options.resamplingMethod = mrpt::bayes::CParticleFilter::prSystematic;
  pf_.m_options.adaptiveSampleSize = false;
  pf_.m_options.BETA = 0.5;  // resample below half the effective sample size, as the reference MCL
  pf_.setVerbosityLevel(mrpt::system::LVL_ERROR);
  motion_.modelSelection = mrpt::obs::CActionRobotMovement2D::mmThrun;
  motion_.thrunModel.alfa1_rot_rot = static_cast<float>(p.alpha_rot_rot);
  motion_.thrunModel.alfa2_rot_trans = static_cast<float>(p.alpha_rot_trans);
  motion_.thrunModel.alfa3_trans_trans = static_cast<float>(p.alpha_trans_trans);
  motion_.thrunModel.alfa4_trans_rot = static_cast<float>(p.alpha_trans_rot);
  motion_.thrunModel.additional_std_XY = 0.002f;
  motion_.thrunModel.additional_std_phi = 0.002f;
}

void MrptLocalization::initialize_around(const std::vector<Pose2d>& poses, double sigma_xy, double sigma_theta) {
  REORIENT_CHECK(!poses.empty(), "MrptLocalization::initialize_around: no poses");
  auto& rng = mrpt::random::getRandomGenerator();
  auto& particles = pdf_.m_particles;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Pose2d& mean = poses[i % poses.size()];
    particles[i].d = to_mrpt(Pose2d(mean.translation().x() + sigma_xy * rng.drawGaussian1D_normalized(),
                                    mean.translation().y() + sigma_xy * rng.drawGaussian1D_normalized(),
                                    mean.heading() + sigma_theta * rng.drawGaussian1D_normalized()));
    particles[i].log_w = 0;
  }
}

void MrptLocalization::map_particles(const std::function<Pose2d(const Pose2d&)>& f) {
  for (auto& p : pdf_.m_particles) p.d = to_mrpt(f(from_mrpt(p.d)));
}

void MrptLocalization::reset_orientation() {
  auto& rng = mrpt::random::getRandomGenerator();
  for (auto& p : pdf_.m_particles) {
    p.d.phi = rng.drawUniform(-pi_v<double>, pi_v<double>);
    p.log_w = 0;
  }
}

void MrptLocalization::step(const Pose2d& odometry, const SplPercepts<double>& percepts) {
  mrpt::obs::CActionCollection actions;
  mrpt::obs::CActionRobotMovement2D move;
  move.computeFromOdometry(mrpt::poses::CPose2D(to_mrpt(odometry)), motion_);
  actions.insert(move);
  mrpt::obs::CSensoryFrame frame;
  if (!percepts.line_points.empty()) frame.insert(line_points_as_scan(percepts, params_));
  pf_.executeOn(pdf_, &actions, &frame);
}

Pose2d MrptLocalization::estimate() const { return from_mrpt(pdf_.getMostLikelyParticle()); }

trials::Peer mrpt_peer(const MrptLocalizationParams& p) {
  return trials::Peer{"mrpt", [p](const SplFieldModel<double>& field, std::uint32_t seed) {
                        return std::unique_ptr<trials::PeerLocalization>(
                            std::make_unique<MrptLocalization>(field_line_grid(field, p), p, seed));
                      }};
}

}  // namespace reorient::peers
