// The worlds a trial can run in.
#include <string>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/sim/room.hpp"
#include "site.hpp"

namespace reorient::trials {

TrialWorld make_world(const Scenario& scenario, std::uint32_t room_seed) {
  scenario.validate();
  if (scenario.world == "spl_2012") {
    const SplFieldModel<double> field(SplFieldDimensions::spl_2012());
    return TrialWorld{scenario.world, sim::World(field, sim::Room::generate(field, room_seed)), field.symmetry_group(),
                      RoomAwarenessParams<double>{}.cylinder, nullptr};
  }
  throw InvalidArgument("make_world: world '" + scenario.world + "' is not available");
}

void check_start(const Scenario& s, const TrialWorld& w) {
  if (w.name == "spl_2012")
    REORIENT_CHECK(w.world.field.on_carpet(s.start.translation()), "run_trial: scenario '", s.name,
                   "' starts off the carpet at (", s.start.x(), ", ", s.start.y(), ")");
}

}  // namespace reorient::trials
