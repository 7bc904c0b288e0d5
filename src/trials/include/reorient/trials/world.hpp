#pragma once
/// @file
/// The worlds a trial runs in: the SPL field of 2012 or the bundled hexagonal arena, each in a generated
/// hall.

#include <cstdint>
#include <memory>
#include <string>

#include "reorient/world/landmark_map.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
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
};

/// The world of `scenario.world` with the room of `room_seed`. The SPL field uses the thesis' cylinder
/// (r = 4 m, 2 × 26 tiles, about the centre); the hexagonal arena, read from the bundled
/// maps/hexagon_arena.geojson (data_path) and analysed for its group, uses 2 × 24 tiles (columns must be
/// a multiple of n = 6) of r = 4 m about its centre.
TrialWorld make_world(const Scenario& scenario, std::uint32_t room_seed);

/// Throws InvalidArgument when the scenario's start is not where the world's robot can stand.
void check_start(const Scenario& s, const TrialWorld& w);

}  // namespace reorient::trials
