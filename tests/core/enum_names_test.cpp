// The enum name tables beside each enum (enum_names.hpp): every table names each value once, in
// declaration order, and the lookups invert each other — what YAML files, streams and to_string rely on.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/image_view.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/features/room_awareness/view_filter.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/world/spl_field.hpp"

using namespace reorient;

namespace {

template <class E>
void check_table() {
  const auto& values = EnumNames<E>::values;
  std::set<std::string> names;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto& [name, value] = values[i];
    INFO(name);
    CHECK(names.insert(name).second);                              // each spelling once
    CHECK(static_cast<std::size_t>(value) == i);                   // declaration order
    CHECK(enum_index(value) == i);
    CHECK(enum_from_index<E>(i) == value);
    CHECK(enum_from_string<E>(to_string(value)) == value);
  }
  CHECK_FALSE(enum_from_index<E>(values.size()).has_value());
  CHECK_FALSE(enum_from_string<E>("no such value").has_value());
  CHECK(std::string(to_string(static_cast<E>(values.size()))) == "?");
}

}  // namespace

TEST_CASE("Every enum's name table names each value once, in declaration order", "[core][enum_names]") {
  check_table<ViewDistanceKind>();
  check_table<HistogramNorm>();
  check_table<UnseenTiles>();
  check_table<ViewMotionModel>();
  check_table<ViewInitialization>();
  check_table<ReorientationCommand>();
  check_table<TrainingPause>();
  check_table<TileExclusion>();
  check_table<PixelFormat>();
  check_table<IntersectionType>();
  CHECK(enum_name_list<ViewMotionModel>() == "about_camera, about_center, static_noise");
}
