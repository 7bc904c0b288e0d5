// The worlds a trial can run in.
#include "reorient/trials/world.hpp"

#include <string>

#include "reorient/data_path.hpp"
#include "reorient/error.hpp"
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
                      field.symmetry_group(),
                      RoomAwarenessParams<double>{}.cylinder, nullptr};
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
                    sym.group, cylinder, std::make_shared<const LandmarkMap<double>>(landmark_map(map))};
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
