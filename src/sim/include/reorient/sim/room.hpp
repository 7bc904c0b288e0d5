#pragma once
/// @file
/// Room: a procedurally generated hall around the field, the background that the room-awareness feature
/// learns (thesis §3.4). The thesis ran its experiments in B-Human's simulator and on a lab field whose
/// surroundings were whatever the lab held (§4.1); to rerun them anywhere we generate that surrounding
/// from a seed instead, so that every `room_seed` is a different but plausible hall.
///
/// World frame: the field's (origin at the field centre, x towards one goal, z up), metres.
///
/// Geometry: a rectangular hall x ∈ [x_min, x_max], y ∈ [y_min, y_max], with flat walls from the floor
/// (z = 0) to the ceiling (z = height). Each wall stands an independently seeded distance beyond the
/// carpet's edge, so the hall itself is already off-centre: the field's 180° rotation about the origin
/// does not map the hall onto itself.
///
/// Wall coordinates: wall w, horizontal position s ∈ [0, length(w)] from the wall's start corner, height z.
/// The walls go counter-clockwise (seen from above) around the hall:
///   w = 0: x = x_max, from (x_max, y_min) towards +y;   w = 1: y = y_max, from (x_max, y_max) towards −x;
///   w = 2: x = x_min, from (x_min, y_max) towards −y;   w = 3: y = y_min, from (x_min, y_min) towards +x.
/// Seen from inside, facing a wall, s therefore grows from right to left.
///
/// Content: a base colour per wall with a vertical lighting gradient (ceiling lights: brighter towards
/// the top), and flat rectangles painted on top in this order (later ones cover earlier ones): posters
/// on the bare wall, the openings through it (windows, doors), then what stands in front of it
/// (furniture and benches, bands of spectators). By default opposite walls never share a base colour,
/// which together with the independent margins and the independently placed items makes the room
/// asymmetric under the field's symmetry — the property the room-awareness feature relies on.
///
/// Twin similarity: real halls are often nearly symmetric (two similar ends, doors on both sides), which
/// makes telling the field's twin poses apart harder. `RoomParams::twin_similarity` = s ∈ [0, 1] controls
/// how much the hall looks the same from a pose and from its twin, the half turn about the carpet centre
/// (the hall is rectangular, so the half turn is the only symmetry it can share with the field). The half
/// turn maps wall w at (s, z) onto wall (w + 2) mod 4 at the same (s, z) once the margins are symmetric,
/// because the walls run counter-clockwise from the corners the half turn swaps.
///  - s = 0 (default): today's room exactly, the same items, colours and margins for every seed.
///  - s > 0: (1) each pair of opposite margins (x_max − carpet and carpet − x_min, likewise in y) is
///    blended towards its mean by s, which keeps the wall lengths; (2) each wall's base colour is blended
///    towards its opposite wall's by s/2 (s = 1: equal); (3) every item, with probability s, gets a twin on
///    the opposite wall at the half-turn image of its span, with the same heights, colours and pattern
///    seed, painted right after its original. The lighting gradient is per hall, so it is symmetric anyway.
///    With s = 1 wall_colour(w, s, z) == wall_colour((w + 2) mod 4, s, z) everywhere: the hall is fully
///    symmetric under the half turn, and nothing in the image tells a pose from its twin.
///
/// Photographed halls (Room::photographed): the geometry of a generated hall, coloured by a 360°
/// photograph of a real interior instead of paint and items. Every point of the walls, the floor beyond
/// the carpet and the ceiling takes the panorama's colour in the direction in which the photographer's
/// camera saw it: from the capture point, the hall's centre at `capture_height` above the floor. The
/// photograph thus becomes a set of surfaces at the hall's distances, and a robot camera elsewhere — lower
/// (a NAO's is at about 0.5 m, a tripod's at about 1.5 m) and off-centre — sees them with the parallax of
/// its own position: what stands low on the walls moves against what stands high as the robot walks. What
/// the photograph shows nearer than the walls (furniture in the room) is flattened onto them, the price of
/// a single panorama without depth.
///
/// Determinism: everything is drawn from one std::mt19937 seeded with `seed`, through our own uniform
/// mapping of its raw 32-bit outputs (the std::*_distribution classes are implementation-defined and
/// would give different rooms with different standard libraries). Patterns inside an item (spectators,
/// window panes) come from an integer hash, not from the generator, so evaluating a pixel has no state.
/// Which items get twins is drawn from a second std::mt19937 seeded from a hash of `seed`, so the main
/// generator's sequence is the same for every twin_similarity (and s = 0 draws nothing extra).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "reorient/enum_names.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::sim {

/// A colour as B, G, R in 0…255 (OpenCV's channel order), before exposure and noise.
struct Bgr {
  double b{0}, g{0}, r{0};
};

enum class WallItemKind { furniture, door, window, poster, spectators };

}  // namespace reorient::sim

namespace reorient {
template <>
struct EnumNames<sim::WallItemKind> {
  static constexpr std::array<std::pair<const char*, sim::WallItemKind>, 5> values{{
    {"furniture", sim::WallItemKind::furniture},
    {"door", sim::WallItemKind::door},
    {"window", sim::WallItemKind::window},
    {"poster", sim::WallItemKind::poster},
    {"spectators", sim::WallItemKind::spectators},
  }};
};
}  // namespace reorient

namespace reorient::sim {

class Panorama;

/// An axis-aligned rectangle on one wall, in wall coordinates.
struct WallItem {
  WallItemKind kind{WallItemKind::poster};
  int wall{0};       ///< 0…3, see the file comment
  double s0{0}, s1{0};  ///< m, horizontal extent along the wall, s0 < s1
  double z0{0}, z1{0};  ///< m, vertical extent, z0 < z1
  Bgr colour;           ///< main colour
  Bgr accent;           ///< second colour (poster stripe, door frame, window frame)
  std::uint32_t pattern{0};  ///< hash seed of the item's internal pattern
};

/// An inclusive integer range of item counts.
struct CountRange {
  int min{0}, max{0};
};

/// Parameters of the room generator. The defaults give a sports hall of the size a lab field stands in.
struct RoomParams {
  double min_margin{2.0};   ///< m, least distance from the carpet edge to a wall
  double max_margin{4.0};   ///< m, largest distance from the carpet edge to a wall
  double height{3.0};       ///< m, ceiling height (walls span z ∈ [0, height])
  CountRange posters{8, 16};        ///< saturated rectangles, 0.6–1.6 m wide, between 0.5 and 2.9 m high
  CountRange doors{1, 3};           ///< dark, 0.9–1.3 m wide, floor to 2 m
  CountRange windows{2, 6};         ///< bright panes with mullions, 1–2.5 m wide, from ~1 m up
  CountRange furniture{3, 8};       ///< benches and cabinets, 1–3 m wide, 0.4–1 m high
  CountRange spectator_bands{2, 4};  ///< standing people, 2–6 m wide, 1.5–1.8 m high
  double lighting_bottom{0.72};  ///< brightness factor of the walls at the floor
  double lighting_top{1.08};     ///< brightness factor at the ceiling
  /// [0, 1], how much the hall looks the same from the field's twin poses (see the file comment); 0 gives
  /// the asymmetric room of earlier versions unchanged, 1 a hall symmetric under the half turn.
  double twin_similarity{0};

  /// Throws InvalidArgument naming the first bad field.
  void validate() const;
};

class Room {
 public:
  /// A room around `field`'s carpet, deterministic for `seed`. Throws InvalidArgument for bad params.
  static Room generate(const SplFieldModel<double>& field, std::uint32_t seed, const RoomParams& params = {});
  /// A room around a carpet of the given half extents (m, centred on the origin), e.g. another map's.
  static Room generate(const Eigen::Vector2d& carpet_half_extent, std::uint32_t seed, const RoomParams& params = {});
  /// The same room around a carpet centred on `carpet_center` instead of the origin (an arena centred at
  /// (1, 2)): the hall of generate(carpet_half_extent, seed, params) translated by carpet_center. Wall
  /// coordinates start at the corners, so the walls' content is identical; only the bounds move.
  static Room generate(const Eigen::Vector2d& carpet_half_extent, const Eigen::Vector2d& carpet_center,
                       std::uint32_t seed, const RoomParams& params = {});
  /// The hall `geometry` (its bounds and height; its paint and items are dropped) coloured by `photo`
  /// seen from the hall's centre at `capture_height` (m, in (0, height)); `yaw` (rad) is the world
  /// heading of the panorama's heading 0. Throws InvalidArgument for a null photo or a bad height or yaw.
  static Room photographed(const Room& geometry, std::shared_ptr<const Panorama> photo, double yaw,
                           double capture_height = 1.5);

  std::uint32_t seed() const { return seed_; }
  double x_min() const { return x_min_; }
  double x_max() const { return x_max_; }
  double y_min() const { return y_min_; }
  double y_max() const { return y_max_; }
  double height() const { return height_; }
  /// The centre of the hall's floor rectangle, world frame [m].
  Eigen::Vector2d center() const { return Eigen::Vector2d(0.5 * (x_min_ + x_max_), 0.5 * (y_min_ + y_max_)); }
  /// m, horizontal distance from `from` (inside the hall) to the nearest wall along `heading` (rad).
  double distance_to_wall(const Eigen::Vector2d& from, double heading) const;
  /// m, length of wall w (0…3).
  double wall_length(int wall) const;
  /// Wall coordinates (s, z) → world point of wall w.
  Eigen::Vector3d wall_to_world(int wall, double s, double z) const;

  /// The colour of wall w at (s, z), items included, before exposure and noise. Outside [0, height] the
  /// height is clamped; s is not checked (the renderer only asks inside the wall).
  Bgr wall_colour(int wall, double s, double z) const;
  /// The floor beyond the carpet and the ceiling at world (x, y).
  Bgr floor_colour_at(double x, double y) const;
  Bgr ceiling_colour_at(double x, double y) const;
  /// The generated hall's uniform floor and ceiling paint (a photographed hall has none: see *_at).
  Bgr floor_colour() const { return floor_; }
  Bgr ceiling_colour() const { return ceiling_; }
  Bgr wall_base_colour(int wall) const { return base_[static_cast<std::size_t>(wall & 3)]; }
  /// All items, in painting order (none in a photographed hall).
  const std::vector<WallItem>& items() const { return items_; }
  /// The photograph of a photographed hall, nullptr for a generated one.
  const std::shared_ptr<const Panorama>& photo() const { return photo_; }
  double photo_yaw() const { return photo_yaw_; }
  const Eigen::Vector3d& capture_point() const { return capture_; }

 private:
  Room() = default;
  Bgr photo_colour(const Eigen::Vector3d& p) const;

  std::uint32_t seed_{0};
  double x_min_{0}, x_max_{0}, y_min_{0}, y_max_{0}, height_{0};
  double light_bottom_{1}, light_top_{1};
  std::array<Bgr, 4> base_{};
  Bgr floor_, ceiling_;
  std::vector<WallItem> items_;
  std::array<std::vector<int>, 4> by_wall_;  ///< item indices per wall, in painting order
  std::shared_ptr<const Panorama> photo_;
  double photo_yaw_{0};
  Eigen::Vector3d capture_{Eigen::Vector3d::Zero()};
};

}  // namespace reorient::sim
