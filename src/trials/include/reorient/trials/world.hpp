#pragma once
/// @file
/// The worlds a trial runs in: the SPL field of 2012 or the bundled hexagonal arena, each in a generated
/// or a photographed hall, and which hall each trial of a batch stands in (Halls).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reorient/world/landmark_map.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/sim/panorama.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/symmetry/symmetry_group.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::trials {

/// What a trial runs in: the rendered world, the map's symmetry group, the cylinder the room-awareness
/// uses about the symmetry centre, and for the arena the landmark map of its localization.
struct TrialWorld {
  std::string name;  ///< Scenario::world
  sim::World world;
  SymmetryGroupd group;
  CylinderParams<double> cylinder;
  std::shared_ptr<const LandmarkMap<double>> landmarks;  ///< arena worlds only
  /// Which hall: "generated <seed>", or the image file's name for a photographed one whatever its heading
  /// and geometry (TrialResult::room, the per-room counts).
  std::string room;
};

/// Which hall each trial of a batch stands in.
///  - photos empty, room_seed set: the generated hall of that seed, the same for every trial;
///  - photos empty, no room_seed: each trial its own generated hall, its seed drawn from the trial seed;
///  - photos set: a photographed hall (Room::photographed) — panorama number trial seed mod |photos|
///    (a batch's trial seeds are consecutive, so k·m trials stand m in each of k panoramas), turned by photo_yaw or, absent, by a heading drawn from the trial seed,
///    on the geometry of the generated hall of room_seed (absent: of a seed drawn from the trial seed).
struct Halls {
  std::optional<std::uint32_t> room_seed;
  std::vector<std::shared_ptr<const sim::Panorama>> photos;
  std::optional<double> photo_yaw;  ///< rad, the world heading of the panoramas' heading 0

  /// The halls of a scenario: its room_image (a file, or a directory of images; loaded and checked
  /// here, InputError naming the file and the reason) and room_image_yaw, with `room_seed`.
  static Halls of(const Scenario& scenario, std::optional<std::uint32_t> room_seed);
  /// Whether every trial stands in the same hall (so one world serves the batch).
  bool same_for_every_trial() const;
};

/// `base` (a make_world) in the hall of trial `trial_seed` under `halls`.
TrialWorld in_hall(const TrialWorld& base, const Scenario& scenario, const Halls& halls, std::uint64_t trial_seed);

/// The world of `scenario.world` with the room of `room_seed`. The SPL field uses the thesis' cylinder
/// (r = 4 m, 2 × 26 tiles, about the centre); the hexagonal arena, read from the bundled
/// maps/hexagon_arena.geojson (data_path) and analysed for its group, uses 2 × 24 tiles (columns must be
/// a multiple of n = 6) of r = 4 m about its centre.
TrialWorld make_world(const Scenario& scenario, std::uint32_t room_seed);

/// Throws InvalidArgument when the scenario's start is not where the world's robot can stand.
void check_start(const Scenario& s, const TrialWorld& w);

}  // namespace reorient::trials
