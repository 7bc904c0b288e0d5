// The worlds a trial can run in.
#include "reorient/trials/world.hpp"

#include <cmath>
#include <random>
#include <string>

#include "reorient/data_path.hpp"
#include "reorient/error.hpp"
#include "draws.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/map/analyze.hpp"
#include "reorient/map/landmarks.hpp"
#include "reorient/map/readers.hpp"
#include "reorient/sim/arena_map.hpp"
#include "reorient/sim/room.hpp"

namespace reorient::trials {

TrialWorld make_world(const Scenario& scenario, std::uint32_t room_seed) {
  scenario.validate();
  sim::RoomParams room;
  room.twin_similarity = scenario.room_twin_similarity;
  if (scenario.world == "spl_2012") {
    const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
    return TrialWorld{scenario.world, sim::World(field, sim::Room::generate(field, room_seed, room)),
                      field.symmetry_group(), RoomAwarenessParams<double>{}.cylinder, nullptr,
                      "generated " + std::to_string(room_seed)};
  }
  // hexagon_arena (Scenario::validate admits no other): map → symmetry group → landmarks and rendering,
  // the whole chain a robot on another map would run.
  const Map map = read_geojson_file(data_path("maps/hexagon_arena.geojson").string());
  const MapSymmetry sym = analyze(map);
  REORIENT_CHECK(sym.group.order() == 6, "make_world: hexagon_arena analysed as n = ", sym.group.order(),
                 ", expected 6");
  const sim::ArenaGeometry arena = sim::arena_geometry(map);
  CylinderParams<double> cylinder = RoomAwarenessParams<double>{}.cylinder;
  cylinder.columns = 24;  // a multiple of n, so a twin's view is the same tiles turned (Cylinder::rotate_tile)
  cylinder.center = sym.group.center();
  return TrialWorld{scenario.world,
                    sim::World::arena(arena, sim::Room::generate(arena.half_extent(), arena.center(), room_seed, room)),
                    sym.group, cylinder, std::make_shared<const LandmarkMap<double>>(landmark_map(map)),
                    "generated " + std::to_string(room_seed)};
}

namespace {

/// The hall's draws come from streams of their own (draws.hpp), numbered apart from a trial's.
std::uint32_t hall_seed(std::uint64_t trial_seed, std::uint32_t use) { return stream_seed(trial_seed, 100 + use); }

sim::Room generated_room(const TrialWorld& base, std::uint32_t seed, double twin_similarity) {
  sim::RoomParams params;
  params.twin_similarity = twin_similarity;
  if (base.world.arena_geometry)
    return sim::Room::generate(base.world.arena_geometry->half_extent(), base.world.arena_geometry->center(), seed,
                               params);
  return sim::Room::generate(base.world.field, seed, params);
}

}  // namespace

Halls Halls::of(const Scenario& scenario, std::optional<std::uint32_t> room_seed) {
  Halls h;
  h.room_seed = room_seed;
  h.photo_yaw = scenario.room_image_yaw;
  if (!scenario.room_image.empty())
    for (const std::string& path : sim::panorama_paths(scenario.room_image))
      h.photos.push_back(std::make_shared<const sim::Panorama>(sim::Panorama::load(path)));
  return h;
}

bool Halls::same_for_every_trial() const {
  return room_seed && (photos.empty() || (photos.size() == 1 && photo_yaw));
}

TrialWorld in_hall(const TrialWorld& base, const Scenario& scenario, const Halls& halls, std::uint64_t trial_seed) {
  const std::uint32_t seed = halls.room_seed ? *halls.room_seed : hall_seed(trial_seed, 0);
  TrialWorld out = base;
  sim::Room room = generated_room(base, seed, scenario.room_twin_similarity);
  out.room = "generated " + std::to_string(seed);
  if (!halls.photos.empty()) {
    // Trial seeds of a batch are consecutive: they take the panoramas in turn, k·m trials m each.
    const auto& photo = halls.photos[trial_seed % halls.photos.size()];
    // A heading in [−π, π) from the raw draw (the std distributions are implementation-defined).
    const double yaw = halls.photo_yaw ? *halls.photo_yaw
                                       : (static_cast<double>(hall_seed(trial_seed, 2)) / 4294967296.0 - 0.5) * 2 *
                                             pi_v<double>;
    room = sim::Room::photographed(room, photo, yaw);
    out.room = photo->name();
  }
  out.world.room = std::move(room);
  out.world.validate();
  return out;
}

void check_start(const Scenario& s, const TrialWorld& w) {
  if (w.name == "spl_2012")
    REORIENT_CHECK(w.world.field.on_carpet(s.start.translation()), "run_trial: scenario '", s.name,
                   "' starts off the carpet at (", s.start.x(), ", ", s.start.y(), ")");
  else
    REORIENT_CHECK(w.landmarks->contains(s.start.translation()), "run_trial: scenario '", s.name,
                   "' starts off the arena's floor at (", s.start.x(), ", ", s.start.y(), ")");
}

}  // namespace reorient::trials
