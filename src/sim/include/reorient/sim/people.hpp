#pragma once
/// @file
/// People around the field: referees, team members and visitors standing and walking in the hall between
/// the field lines and the walls. Real halls are never empty, and people occlude the walls that the
/// room-awareness learns (thesis §3.4): a background model trained on an empty hall must cope with parts
/// of it being hidden, differently from frame to frame. Crowd generates and moves them; the renderer draws
/// them (render(..., people), renderer.hpp).
///
/// Geometry: a person is an upright cylinder with a flat top (radius of the shoulders, the person's
/// height), coloured in three bands — trousers, shirt, head — which is what a low camera needs to tell a
/// person from a wall: an opaque column of clothing colours, a head on top.
///
/// Where people are: the band between two axis-aligned rectangles, the inner one the field lines' outer
/// rectangle grown by keep_out (nobody steps onto the field), the outer one the walls shrunk by
/// wall_clearance (nobody walks in the wall). The band holds a person's whole footprint, not only their
/// centre: the rectangles are grown and shrunk by the radius too. Walkers move along straight segments,
/// each inside one of the band's four side strips (x beyond the inner rectangle's right edge, y beyond its
/// top edge, …); strips are convex and adjacent ones overlap in a corner square, so a route from strip to
/// strip through a point in each corner square it passes never crosses the inner rectangle.
///
/// Determinism: everything is drawn from one std::mt19937 seeded with `seed`, through our own mappings of
/// its raw 32-bit outputs (as in room.hpp: the std::*_distribution classes are implementation-defined).
/// Heights are normal through the sum of twelve uniforms (Irwin–Hall), which needs no libm call, so a seed
/// gives the same crowd with every standard library. step() draws the walkers' next waypoints from the same
/// generator: the same seed and the same sequence of steps give the same positions.

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/sim/room.hpp"

namespace reorient::sim {

/// A standing or walking adult: an upright cylinder with a flat top, in clothing bands, world frame.
struct Person {
  Eigen::Vector2d center{Eigen::Vector2d::Zero()};  ///< m, world frame
  double radius{0.2};                               ///< m, half the shoulder width
  double height{1.72};                              ///< m
  /// Bands from the floor: trousers z ∈ [0, 0.47 h), shirt [0.47 h, 0.82 h), head [0.82 h, h]; the flat
  /// top, seen from above, is the head colour at 0.9, as the robots' tops are.
  Bgr trousers, shirt, head;
};

/// Band boundaries of Person, as fractions of the height: where the trousers end and where the head begins.
inline constexpr double person_waist = 0.47;
inline constexpr double person_neck = 0.82;

/// The colours people are dressed in: each person takes one entry of each list, varied by ±variation in
/// brightness and by a third of that per channel. The defaults (documented in people.cpp) are dark
/// trousers (jeans blues, black, greys, khaki, brown), shirts of every hue from white and black to
/// saturated red, yellow, green and blue, and heads in skin tones from light to dark and hair colours
/// (people facing away).
struct ClothingPalette {
  std::vector<Bgr> trousers = default_trousers();
  std::vector<Bgr> shirts = default_shirts();
  std::vector<Bgr> heads = default_heads();
  double variation{0.12};  ///< [0, 0.5]: relative brightness spread around a palette entry

  static std::vector<Bgr> default_trousers();
  static std::vector<Bgr> default_shirts();
  static std::vector<Bgr> default_heads();

  /// Throws InvalidArgument naming the first bad member (an empty list, a colour outside [0, 255], a bad
  /// variation).
  void validate() const;
};

/// Parameters of a crowd. The defaults give the handful of people a match or a lab session has around
/// the field, half of them standing.
struct CrowdParams {
  int count_min{6};  ///< people, at least (the count is drawn uniformly from [count_min, count_max])
  int count_max{8};  ///< people, at most (≤ 1000)
  double height_mean{1.72};  ///< m, [1.45, 2.05]: mean of the normal height draws
  double height_sd{0.095};   ///< m, [0, 1]: their standard deviation; draws are clamped to [1.45, 2.05]
  double speed_min{0.3};     ///< m/s, ≥ 0: slowest walking speed (uniform per walker)
  double speed_max{1.2};     ///< m/s, [speed_min, 10]: fastest walking speed
  double standing_fraction{0.5};  ///< [0, 1]: share of people (rounded) who stand still at their place
  double keep_out{0.3};        ///< m, ≥ 0: beyond the field lines' outer rectangle, where nobody enters
  double wall_clearance{0.4};  ///< m, ≥ 0: least distance of anyone from the walls

  /// Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
};

/// Height clamp of CrowdParams' draws, m: the span of adults one meets in a hall.
inline constexpr double person_height_min = 1.45;
inline constexpr double person_height_max = 2.05;

/// What a robot at `robot` detects as obstacles among `occluders` (people, or RobotOccluder: anything
/// with a world-frame centre, a radius and a height): those within `range` m, as discs of their radius
/// plus a 0.1 m margin and their height, robot frame (what tile_projection.hpp excludes tiles behind),
/// appended to `out`.
template <class Occluder>
void detect_obstacles(const std::vector<Occluder>& occluders, const Pose2d& robot, double range,
                      std::vector<ObstacleDisc<double>>& out) {
  const Pose2d to_robot = robot.inverse();
  for (const Occluder& o : occluders) {
    const Eigen::Vector2d r = to_robot * o.center;
    if (r.norm() <= range) out.emplace_back(r, o.radius + 0.1, o.height);
  }
}

/// The people a robot at `robot` detects as obstacles (detect_obstacles).
inline std::vector<ObstacleDisc<double>> detected_obstacles(const std::vector<Person>& people, const Pose2d& robot,
                                                           double range) {
  std::vector<ObstacleDisc<double>> out;
  detect_obstacles(people, robot, range, out);
  return out;
}

/// People in the band around the field, some standing, some walking from waypoint to waypoint.
class Crowd {
 public:
  /// People in the band between the field lines' outer rectangle (half extents `lines_half_extent`,
  /// centred on `field_center`) grown by keep_out, and the room's walls shrunk by wall_clearance (see the
  /// file comment), dressed from `clothing`. Deterministic for `seed`. For an arena world, pass the
  /// arena's half_extent() and center(). Throws InvalidArgument for bad params, a bad palette, a bad
  /// rectangle, or a band of no width on some side.
  Crowd(const Room& room, const Eigen::Vector2d& lines_half_extent, const Eigen::Vector2d& field_center,
        const CrowdParams& params, std::uint32_t seed, const ClothingPalette& clothing = ClothingPalette{});

  /// Advances everyone by dt s (finite, ≥ 0): each walker follows its route at its speed and, at its
  /// waypoint, draws the next one uniformly in the band; standers stay where they are. Throws
  /// InvalidArgument for a negative or non-finite dt.
  void step(double dt);

  /// Everyone, in a fixed order, for render(..., people).
  const std::vector<Person>& people() const { return people_; }
  /// m/s, person i's walking speed; 0 for those who stand.
  double speed(std::size_t i) const;

 private:
  /// A point uniformly distributed over the band (for a person's centre).
  Eigen::Vector2d draw_in_band();
  /// A point uniformly distributed over corner square k (0: +x +y, then counter-clockwise).
  Eigen::Vector2d draw_in_corner(int k);
  /// The route from p to q (q last), through a point in every corner square between their strips.
  std::vector<Eigen::Vector2d> route(const Eigen::Vector2d& p, const Eigen::Vector2d& q);
  /// Uniform in [a, b) from one draw of rng_.
  double uniform(double a, double b);

  std::mt19937 rng_;  ///< draws the crowd at construction, then the walkers' waypoints
  /// The band for a centre, (min, max) corners: outside the inner rectangle, inside the outer one (both
  /// already grown / shrunk by the radius, so that the whole footprint keeps to the band).
  Eigen::Vector2d inner_lo_, inner_hi_, outer_lo_, outer_hi_;
  std::vector<Person> people_;
  std::vector<double> speed_;  ///< m/s per person, 0 for those who stand
  std::vector<std::vector<Eigen::Vector2d>> routes_;  ///< per walker, the points still ahead, next first
};

}  // namespace reorient::sim
