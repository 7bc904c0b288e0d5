#pragma once
/// @file
/// Projection of the Cylinder's tiles into the camera image for one robot pose (thesis §3.4.1 with
/// eq. 3.9–3.12), and the tiles that must not be learned or compared, each with its reason (§3.4.1:
/// partly visible tiles; §3.4.3 and Fig. 3.10: too close, too steep, blocked by robots or obstacles).
///
/// A tile's image is the quadrilateral of its four projected corners. The corners of a tile are coplanar
/// (a vertical chord rectangle of the cylinder), so with all four in front of the camera the quadrilateral
/// is convex. Its top and bottom edges approximate the projected arcs, which bulge outwards by the sagitta
/// r·(1 − cos(π/columns)) — 3 cm for the thesis' 4 m and 26 columns.
///
/// Every tile lands in exactly one of `visible` and `excluded`. The reason of an excluded tile is the first
/// that applies in this order (cheap and pose-only first; obstacles, the only per-frame input, last):
///  1. BehindCamera       — a corner on or behind the camera plane (z_C <= 0); no quadrilateral.
///  2. OutOfView          — the quadrilateral's bounding box misses the image entirely.
///  3. TooClose           — camera centre to tile centre closer than `min_distance`.
///  4. TooSteep           — the ray from the tile centre to the camera makes more than `max_incidence`
///                          with the wall's inward normal (a camera outside the cylinder sees every tile
///                          from behind, incidence > 90°).
///  5. PartlyOutsideImage — some corner outside the image shrunk by `image_margin`.
///  6. Occluded           — an obstacle disc hides some part of the tile.
///
/// Obstacles are vertical cylinders standing on the ground, given in the ROBOT frame (ObstacleDisc):
/// sonar echoes and visually detected robots are measured relative to the robot, so they stay correct
/// whichever twin pose the belief holds, and the projection stays equivariant under the map's symmetry
/// without moving them. Team-mates known in world coordinates are converted by the caller (pose⁻¹ · p).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/geometry/pose2.hpp"

namespace reorient {

enum class TileExclusion : std::uint8_t {
  none,
  behind_camera,
  out_of_view,
  too_close,
  too_steep,
  partly_outside_image,
  occluded
};

/// Spelt as drawn on the camera plots and named in messages.
template <>
struct EnumNames<TileExclusion> {
  static constexpr std::array<std::pair<const char*, TileExclusion>, 7> values{{
    {"none", TileExclusion::none},
    {"behind camera", TileExclusion::behind_camera},
    {"out of view", TileExclusion::out_of_view},
    {"too close", TileExclusion::too_close},
    {"too steep", TileExclusion::too_steep},
    {"partly outside image", TileExclusion::partly_outside_image},
    {"occluded", TileExclusion::occluded},
  }};
};

template <class Scalar>
struct TileProjectionParams {
  /// m, optical centre to tile centre. Near tiles cover a large, fast-changing image area and are the most
  /// likely to be hidden by people at the field's edge (§3.4.3 gives no value; 1 m is our choice).
  Scalar min_distance{1};
  /// rad, largest angle between the ray (tile centre → camera) and the wall's inward normal (§3.4.3 gives
  /// no value; 60° is our choice: beyond it a tile shrinks to a sliver whose histogram is dominated by a
  /// few columns of pixels).
  Scalar max_incidence{pi_v<Scalar> / Scalar(3)};
  /// px, how far inside the image every corner must lie; > 0 leaves room for pose error at the border.
  Scalar image_margin{0};

  void validate() const {
    using std::isfinite;
    REORIENT_CHECK(isfinite(min_distance) && min_distance >= 0,
                   "TileProjectionParams: min_distance must be >= 0 m, got ", min_distance);
    REORIENT_CHECK(isfinite(max_incidence) && max_incidence > 0 && max_incidence <= pi_v<Scalar>,
                   "TileProjectionParams: max_incidence must be in (0, pi] rad, got ", max_incidence);
    REORIENT_CHECK(isfinite(image_margin) && image_margin >= 0,
                   "TileProjectionParams: image_margin must be >= 0 px, got ", image_margin);
  }
};

/// An obstacle: a vertical cylinder on the ground, in the robot frame (see the file comment).
template <class Scalar>
struct ObstacleDisc {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  // A constructor rather than default member initialisers: GCC 12 crashes on brace-initialising the
  // aggregate form inside a vector's initialiser list.
  ObstacleDisc() : ObstacleDisc(Vector2::Zero(), Scalar(0)) {}
  ObstacleDisc(const Vector2& center_, Scalar radius_, Scalar height_ = std::numeric_limits<Scalar>::infinity())
      : center(center_), radius(radius_), height(height_) {}

  Vector2 center;  ///< m, robot frame
  Scalar radius;   ///< m, >= 0
  Scalar height;   ///< m, top above the ground; ∞ (the default) when unknown, as for a sonar echo
};

template <class Scalar>
struct ProjectedTile {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  int tile{-1};
  TileExclusion exclusion{TileExclusion::none};
  /// False only for BehindCamera, where some corner has no image.
  bool has_corners{false};
  /// Image points of Cylinder::tile_corners(tile), in that order: (a0, z0), (a1, z0), (a1, z1), (a0, z1)
  /// with a0 < a1 the column's polar angles — seen from inside the cylinder that is lower-right,
  /// lower-left, upper-left, upper-right.
  std::array<Vector2, 4> corners{};
  Scalar distance{0};   ///< m, optical centre to tile centre
  Scalar incidence{0};  ///< rad, see TileProjectionParams::max_incidence
};

/// The per-frame output; reuse one instance across frames and project_tiles does not allocate.
template <class Scalar>
struct TileProjection {
  std::vector<ProjectedTile<Scalar>> visible;
  std::vector<ProjectedTile<Scalar>> excluded;

  void clear() {
    visible.clear();
    excluded.clear();
  }
  void reserve(int tiles) {
    visible.reserve(static_cast<std::size_t>(tiles));
    excluded.reserve(static_cast<std::size_t>(tiles));
  }
};

namespace detail {

template <class Scalar>
void check_obstacle(const ObstacleDisc<Scalar>& o, std::size_t index) {
  using std::isfinite;
  REORIENT_CHECK(o.center.allFinite(), "project_tiles: obstacle ", index, " centre must be finite");
  REORIENT_CHECK(isfinite(o.radius) && o.radius >= 0, "project_tiles: obstacle ", index, " radius must be >= 0 m, got ",
                 o.radius);
  REORIENT_CHECK(o.height > 0, "project_tiles: obstacle ", index, " height must be > 0 m, got ", o.height);
}

/// Whether the vertical cylinder `o` hides some part of the tile seen from `cam` (all in the robot frame).
/// Horizontally: the obstacle's angular interval seen from the camera overlaps the tile's, and its near
/// side is closer than the tile's far side. Vertically: its top rises above the lowest sight line to the
/// tile (camera to the bottom edge) somewhere over its footprint. Conservative by construction: it may
/// call a tile occluded that is only nearly so, never the other way round.
template <class Scalar>
bool occludes(const ObstacleDisc<Scalar>& o, const Eigen::Matrix<Scalar, 3, 1>& cam,
              const std::array<Eigen::Matrix<Scalar, 3, 1>, 4>& corners, const Eigen::Matrix<Scalar, 3, 1>& center) {
  using std::asin;
  using std::atan2;
  using std::max;
  using std::min;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const Vector2 c = cam.template head<2>();
  const Vector2 to_o = o.center - c;
  const Scalar d = to_o.norm();
  if (d <= o.radius) return true;  // the camera stands inside the footprint: nothing sensible is visible
  const Vector2 to_t = center.template head<2>() - c;
  const Scalar phi_t = atan2(to_t.y(), to_t.x());
  Scalar lo = std::numeric_limits<Scalar>::infinity(), hi = -lo, far = to_t.norm();
  for (const auto& p : corners) {
    const Vector2 q = p.template head<2>() - c;
    const Scalar a = angle_diff(atan2(q.y(), q.x()), phi_t);
    lo = min(lo, a);
    hi = max(hi, a);
    far = max(far, q.norm());
  }
  const Scalar beta = asin(o.radius / d), a_o = angle_diff(atan2(to_o.y(), to_o.x()), phi_t);
  if (!(a_o - beta < hi && a_o + beta > lo)) return false;
  if (d - o.radius >= far) return false;
  const Scalar horizontal = to_t.norm();
  if (!(horizontal > Scalar(0))) return true;
  const Scalar z0 = min(min(corners[0].z(), corners[1].z()), min(corners[2].z(), corners[3].z()));
  const Scalar s_near = max(d - o.radius, Scalar(0)), s_far = max(s_near, min(d + o.radius, horizontal));
  const Scalar s = z0 >= cam.z() ? s_near : s_far;  // where the bottom sight line is lowest over the footprint
  return o.height > cam.z() + (z0 - cam.z()) * s / horizontal;
}

}  // namespace detail

/// Projects every tile of `cylinder` for a robot at `robot_pose` (world frame) whose camera sits at
/// `extrinsics` on the robot, and sorts the tiles into out.visible and out.excluded (cleared first), both in
/// ascending tile order. `obstacles` are in the robot frame.
template <class Scalar>
void project_tiles(const Cylinder<Scalar>& cylinder, const Pose2<Scalar>& robot_pose,
                   const CameraExtrinsics<Scalar>& extrinsics, const PinholeCamera<Scalar>& camera,
                   const TileProjectionParams<Scalar>& params, const std::vector<ObstacleDisc<Scalar>>& obstacles,
                   TileProjection<Scalar>& out) {
  using std::acos;
  using std::max;
  using std::min;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  params.validate();
  for (std::size_t i = 0; i < obstacles.size(); ++i) detail::check_obstacle(obstacles[i], i);
  out.clear();

  const auto world_to_camera = extrinsics.world_to_camera(robot_pose);
  const Vector3 cam_world = extrinsics.center_in_world(robot_pose);
  const auto world_to_robot = CameraExtrinsics<Scalar>::robot_to_world(robot_pose).inverse(Eigen::Isometry);
  const Vector3 cam_robot = extrinsics.center_in_robot();
  const Scalar width = Scalar(camera.width()), height = Scalar(camera.height());

  for (int t = 0; t < cylinder.tiles(); ++t) {
    ProjectedTile<Scalar> pt;
    pt.tile = t;
    const std::array<Vector3, 4> corners = cylinder.tile_corners(t);
    const Vector3 center = cylinder.tile_center(t);

    const Vector3 to_cam = cam_world - center;
    pt.distance = to_cam.norm();
    // The normal of the wall itself: towards the wall's centre, the symmetry centre without an offset.
    const Vector2 axis = cylinder.wall_center();
    Vector3 inward(axis.x() - center.x(), axis.y() - center.y(), Scalar(0));
    inward /= inward.norm();  // the radius is > 0, so the tile centre is never on the axis
    pt.incidence = pt.distance > Scalar(0) ? acos(max(Scalar(-1), min(Scalar(1), inward.dot(to_cam) / pt.distance)))
                                           : pi_v<Scalar> / Scalar(2);

    bool all_projected = true;
    for (int k = 0; k < 4; ++k) {
      const auto uv = camera.project(world_to_camera * corners[static_cast<std::size_t>(k)]);
      if (!uv) {
        all_projected = false;
        break;
      }
      pt.corners[static_cast<std::size_t>(k)] = *uv;
    }
    if (!all_projected) {
      pt.exclusion = TileExclusion::behind_camera;
      pt.corners.fill(Vector2::Zero());
      out.excluded.push_back(pt);
      continue;
    }
    pt.has_corners = true;

    Scalar u0 = pt.corners[0].x(), u1 = u0, v0 = pt.corners[0].y(), v1 = v0;
    bool inside = true;
    for (const auto& p : pt.corners) {
      u0 = min(u0, p.x());
      u1 = max(u1, p.x());
      v0 = min(v0, p.y());
      v1 = max(v1, p.y());
      inside = inside && camera.contains(p, params.image_margin);
    }

    if (u1 < Scalar(0) || u0 > width || v1 < Scalar(0) || v0 > height) {
      pt.exclusion = TileExclusion::out_of_view;
    } else if (pt.distance < params.min_distance) {
      pt.exclusion = TileExclusion::too_close;
    } else if (pt.incidence > params.max_incidence) {
      pt.exclusion = TileExclusion::too_steep;
    } else if (!inside) {
      pt.exclusion = TileExclusion::partly_outside_image;
    } else if (!obstacles.empty()) {
      std::array<Vector3, 4> corners_robot;
      for (std::size_t k = 0; k < 4; ++k) corners_robot[k] = world_to_robot * corners[k];
      const Vector3 center_robot = world_to_robot * center;
      for (const auto& o : obstacles) {
        if (detail::occludes(o, cam_robot, corners_robot, center_robot)) {
          pt.exclusion = TileExclusion::occluded;
          break;
        }
      }
    }
    (pt.exclusion == TileExclusion::none ? out.visible : out.excluded).push_back(pt);
  }
}

/// project_tiles without obstacles.
template <class Scalar>
void project_tiles(const Cylinder<Scalar>& cylinder, const Pose2<Scalar>& robot_pose,
                   const CameraExtrinsics<Scalar>& extrinsics, const PinholeCamera<Scalar>& camera,
                   const TileProjectionParams<Scalar>& params, TileProjection<Scalar>& out) {
  static const std::vector<ObstacleDisc<Scalar>> none;
  project_tiles(cylinder, robot_pose, extrinsics, camera, params, none, out);
}

}  // namespace reorient
