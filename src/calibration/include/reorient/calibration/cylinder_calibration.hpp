#pragma once
/// @file
/// calibrate_cylinder(): the histogram cylinder (thesis §3.4.1) fitted to the hall it stands for, from
/// camera views taken at two or more places whose poses are trusted (a walking training phase;
/// docs/calibration.md, "The cylinder").
///
/// With CylinderCalibrationParams::elevation_band the radius and offset are judged on tiles cut between
/// two elevations from each view's camera instead, and the band on the wall tiles after them (see there).
///
/// What is estimated: the radius r, the height band [z_min, z_max] and the wall offset o
/// (CylinderParams::wall_offset: the cylinder stays on the symmetry centre, the wall it stands for is
/// centred on centre + o). The rows, columns, first column and centre are kept.
///
/// The objective: the same tile must look the same from everywhere. For a candidate cylinder every view
/// is cut into tiles (perceive(), thesis §3.4.1–3.4.2) and, per tile t seen in N_t views, the spread
///
///     S_t = (1 / N_t) Σ_i f_ssd(h_{t,i}, m_t),   m_t = (1 / N_t) Σ_i h_{t,i}          (f_ssd: eq. 3.21)
///
/// is the mean SSD of the tile's histograms to their mean — half the mean SSD over all pairs of its
/// views. With a wrong radius, a wall point the cylinder calls one tile is a different piece of the hall
/// from each place, and S_t grows with the distance between the places.
///
/// Refused (CalibrationError, with the counts): fewer than min_frames usable frames, all frames taken from
/// fewer than min_places places (the radius is then unobservable: from one place every radius gives the
/// same tiles up to parallax of the head), fewer than min_tiles tiles seen in min_views views from at least
/// two places, a solve that does not converge or whose result is unusable (with Ceres' summary line).

#include <optional>
#include <string>
#include <vector>

#include "reorient/calibration/camera_calibration.hpp"
#include "reorient/calibration/view_frame.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/geometry/camera_mount.hpp"
#include "reorient/geometry/pinhole_camera.hpp"

namespace reorient::calibration {

struct CylinderCalibrationParams {
  /// How tiles are projected and binned while fitting; the defaults sample every second pixel
  /// (thousands of samples per tile on a 640 × 480 image, hundreds on 160 × 120).
  PerceptionParams<double> perception{default_perception()};
  /// m, the bracket of the coarse search over the radius, and its number of grid points (≥ 2).
  double radius_min{2.5}, radius_max{12.0};
  int radius_steps{20};
  /// m, the coarse search over the wall offset: a grid of (2k + 1)² offsets of `offset_steps` = k ≥ 0
  /// per side with spacing max_offset / k; 0 skips it. Also the bound of each offset component.
  double max_offset{1.25};
  int offset_steps{2};
  /// m: the band's height is kept above this, its edges within [band_floor, band_ceiling]. A band may not
  /// shrink to a strip of one colour: such a strip looks the same from everywhere whatever the radius.
  double min_band_height{0.8};
  double band_floor{0.1}, band_ceiling{2.6};
  bool fit_band{true}, fit_offset{true};
  /// SSD, > 0: views of a tile farther than this from its mean (a person in front of it, a door opened)
  /// count less — the scale of the Cauchy loss on each view's residual.
  double outlier_ssd{0.05};
  /// m, > 0: the steps of the central differences in r, in the band's edges and in the offset (see
  /// cylinder_calibration.cpp for why they are this large).
  double radius_step{0.25}, band_step{0.1}, offset_step{0.25};
  int max_iterations{30};  ///< ≥ 1, Ceres iterations
  int min_frames{12};      ///< ≥ 1, frames with at least one perceived tile
  int min_places{2};       ///< ≥ 2, places at least place_separation apart
  double place_separation{0.5};  ///< m, > 0
  int min_views{3};        ///< ≥ 2: a tile's views needed for it to count
  int min_tiles{8};        ///< ≥ 1: tiles with min_views views from two or more places

  /// The radius and wall offset judged on tiles cut between two elevations above the horizontal as seen
  /// from each view's camera, instead of between the band's two heights on the wall. A walking robot's
  /// camera is tilted, frame by frame, by degrees the view does not record (the torso's sway, the
  /// localization's error); a wall tile seen from a nearer cylinder is taller in the image, so the same
  /// tilt changes less of it, and the spread then favours too small a radius. A tile of an elevation band
  /// has the same angular height at every radius, so the tilt costs every candidate alike and the radius
  /// is judged by where the tiles' edges fall across the image, the parallax between places. On these
  /// tiles the band is not a height: with fit_band it is fitted afterwards on the wall tiles, the radius
  /// and offset held; without, the initial band is kept as given. Absent: everything on the wall tiles
  /// of the feature (the fit of the file comment).
  struct ElevationBand {
    double min{0.0};   ///< rad, > −1: the lower edge's elevation (0: the camera's height)
    double max{0.26};  ///< rad, > min, < 1.4: the upper edge's
  };
  std::optional<ElevationBand> elevation_band;

  /// The perception used unless told otherwise: every second pixel, and tiles of at least 20 samples.
  static PerceptionParams<double> default_perception() {
    PerceptionParams<double> p;
    p.histogram.step = 2;
    p.histogram.min_samples = 20;
    return p;
  }
  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// The spread of the tiles' histograms between viewpoints for one cylinder (S_t of the file comment,
/// over the tiles seen in at least min_views views).
struct TileSpread {
  double mean{0};    ///< mean of S_t over the tiles
  double median{0};  ///< median of S_t over the tiles
  int tiles{0};      ///< tiles that count
  int views{0};      ///< their views in all
};

/// Standard deviations of the fitted values (m); nullopt members were not fitted.
struct CylinderStd {
  double radius{0};
  std::optional<double> z_min, z_max;
  std::optional<Eigen::Vector2d> wall_offset;
};

struct CylinderCalibration {
  CylinderParams<double> cylinder;  ///< the initial cylinder with the fitted radius, band and offset
  /// From ceres::Covariance at the solution, scaled by the residuals' variance (the views' histograms
  /// are not measurements of known noise); nullopt when the covariance is rank deficient at the solution
  /// (`std_note` says so).
  std::optional<CylinderStd> std;
  std::string std_note;
  /// The initial and the fitted cylinder over every frame given, both on the tiles that both show in
  /// min_views views (a mean over different tiles would compare different parts of the hall).
  TileSpread before;
  TileSpread after;
  int frames_used{0};    ///< frames with a perceived tile under the initial cylinder
  int places{0};         ///< distinct places among them
  int tiles_used{0};     ///< tiles in the refinement
  double grid_radius{0};  ///< m, the coarse search's best radius, where the refinement started
  std::string summary;   ///< Ceres' one-line report
};

/// The spread of `cylinder`'s tiles over `frames`, each perceived with `camera` on `mount` at its pose and
/// head readings. Throws InvalidArgument for a frame whose image does not match the camera (naming it).
TileSpread tile_spread(const std::vector<ViewFrame>& frames, const PinholeCamerad& camera,
                       const CameraMount<double>& mount, const CylinderParams<double>& cylinder,
                       const PerceptionParams<double>& perception, int min_views = 3);

/// Fits `initial`'s radius, band and wall offset to the hall seen in `frames` (file comment). Throws
/// InvalidArgument for bad params, camera, mount or cylinder, or a frame with a bad image or non-finite
/// head readings (naming the frame); CalibrationError as in the file comment. The same frames in any
/// order give the same result.
CylinderCalibration calibrate_cylinder(const std::vector<ViewFrame>& frames, const PinholeCamerad& camera,
                                       const CameraMount<double>& mount, const CylinderParams<double>& initial,
                                       const CylinderCalibrationParams& params = {});

}  // namespace reorient::calibration
