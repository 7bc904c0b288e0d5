#pragma once
// MRPT's particle-filter localization (mrpt::slam::CMonteCarloLocalization2D) on the SPL field, as a
// trials::PeerLocalization: the localization a C++ team without ROS would pick, set up the way MRPT's
// documentation sets it up for a map of lines — an occupancy grid whose occupied cells are the field lines,
// Thrun's likelihood field, the field-line points of each frame as a 360° range scan, the odometry through
// Thrun's motion model. It has no symmetry handling of any kind (docs/experiments.md, "Beside MRPT").

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/slam/CMonteCarloLocalization2D.h>

#include "reorient/trials/peer_localization.hpp"

namespace reorient::peers {

/// What the peer is set to; the defaults mirror the reference MCL's (docs/experiments.md lists both).
struct MrptLocalizationParams {
  std::size_t particles{300};
  double grid_resolution_m{0.02};
  double line_width_m{0.05};  ///< cells within half of it from a line's centre are occupied
  double hit_sigma_m{0.1};    ///< LF_stdHit of the likelihood field
  int scan_rays{720};         ///< rays of the 360° scan the line points are binned into (0.5° apart)
  double scan_max_range_m{10};
  /// Thrun's odometry model, as the reference MCL's (rot from rot, rot from trans, trans from trans,
  /// trans from rot).
  double alpha_rot_rot{0.1}, alpha_rot_trans{0.1}, alpha_trans_trans{0.1}, alpha_trans_rot{0.02};
};

/// The field's lines as an occupancy grid (free everywhere else), with Thrun's likelihood field set up.
std::shared_ptr<mrpt::maps::COccupancyGridMap2D> field_line_grid(const SplFieldModel<double>& field,
                                                                 const MrptLocalizationParams& p);

/// The percept's line points (robot frame) as a 360° scan: each point on the ray nearest its bearing,
/// the nearest point where two share a ray; rays without a point invalid.
mrpt::obs::CObservation2DRangeScan::Ptr line_points_as_scan(const SplPercepts<double>& z, const MrptLocalizationParams& p);

class MrptLocalization final : public trials::PeerLocalization {
 public:
  /// `grid` is this filter's own: MRPT fills its likelihood cache lazily, from const methods, so a grid
  /// is not shared between threads. `seed` seeds this thread's MRPT random generator (thread-local), so a
  /// trial depends on its seeds only.
  MrptLocalization(std::shared_ptr<mrpt::maps::COccupancyGridMap2D> grid, const MrptLocalizationParams& p,
                   std::uint32_t seed);

  void initialize_around(const std::vector<Pose2d>& poses, double sigma_xy, double sigma_theta) override;
  void map_particles(const std::function<Pose2d(const Pose2d&)>& f) override;
  void reset_orientation() override;
  void step(const Pose2d& odometry, const SplPercepts<double>& percepts) override;
  /// The most likely particle: the mean of a cloud on two twins would lie between them.
  Pose2d estimate() const override;

  /// The filter, for the benchmark.
  const mrpt::slam::CMonteCarloLocalization2D& filter() const { return pdf_; }

 private:
  std::shared_ptr<mrpt::maps::COccupancyGridMap2D> grid_;
  MrptLocalizationParams params_;
  mrpt::slam::CMonteCarloLocalization2D pdf_;
  mrpt::bayes::CParticleFilter pf_;
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion_;
};

/// The trials' peer: "mrpt", one grid and filter per trial.
trials::Peer mrpt_peer(const MrptLocalizationParams& p = {});

}  // namespace reorient::peers
