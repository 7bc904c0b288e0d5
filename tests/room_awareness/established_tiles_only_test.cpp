// EstablishedTilesOnly: in play (PoseTrust::behaviour) a frame refines only tiles the training phase
// (PoseTrust::caller) saw min_count times; the training phase learns every tile as the thesis does.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <random>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/established_tiles_only.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "synthetic_room.hpp"

using namespace reorient;
using reorient::testing::perceive_columns;
using reorient::testing::random_histogram;
using reorient::testing::random_room;

TEST_CASE("EstablishedTilesOnly refuses in play exactly the tiles seen fewer than min_count times",
          "[room_awareness][components][established_tiles_only]") {
  rc::prop("any history of sightings, any min_count and window", [] {
    const int window = *rc::gen::inRange(1, 20);
    const int min_count = *rc::gen::inRange(1, 30);
    const int sightings = *rc::gen::inRange(0, 40);
    std::mt19937 rng(static_cast<unsigned>(*rc::gen::inRange(0, 1000)));
    BackgroundModel<double> model(3, window);
    for (int k = 0; k < sightings; ++k) model.update(1, random_histogram<double>(rng));
    const EstablishedTilesOnly<double> only(EstablishedTilesOnlyParams<double>{min_count});
    const ColourHistogram<double> h = random_histogram<double>(rng);
    const bool established = std::min(sightings, window) >= std::min(min_count, window);
    RC_ASSERT(only.refuses(model, 1, h, PoseTrust::behaviour) == !established);
    RC_ASSERT(!only.refuses(model, 1, h, PoseTrust::caller));
    RC_ASSERT(only.refuses(model, 0, h, PoseTrust::behaviour));  // never seen
  });
  CHECK_THROWS_WITH(EstablishedTilesOnlyParams<double>{0}.validate(),
                    Catch::Contains("EstablishedTilesOnlyParams: min_count must be >= 1, got 0"));
}

TEST_CASE("With EstablishedTilesOnly play learns only the tiles the training phase established",
          "[room_awareness][components][established_tiles_only]") {
  const SymmetryGroupd field(2, Eigen::Vector2d::Zero());
  const Cylinderd cyl{CylinderParams<double>{}};
  const CameraView<double> cam{Eigen::Vector3d(-1.5, -2.0, 0.5), 1.5707963267948966, 0.0};
  const Pose2d estimate{-1.5, -2.0, 1.5707963267948966};
  const auto still = CameraMotion<double>::stationary(cam);
  std::mt19937 rng(11);
  const BackgroundModel<double> room = random_room(cyl, rng);
  const int columns = cyl.columns();
  const auto trained = perceive_columns(cyl, room, 5, 5, 0.002, rng);            // the training's view
  const auto elsewhere = perceive_columns(cyl, room, 5 + columns / 2, 5 + columns / 2, 0.002, rng);
  auto both = trained;
  both.insert(both.end(), elsewhere.begin(), elsewhere.end());

  RoomAwarenessParams<double> p;
  p.min_trained_fraction = 0;
  RoomAwarenessd thesis(field, p);
  p.components.set(EstablishedTilesOnlyParams<double>{2});
  RoomAwarenessd only(field, p);
  for (RoomAwarenessd* f : {&thesis, &only}) {
    f->update(trained, still, estimate, PoseTrust::caller);
    f->update(trained, still, estimate, true);  // the bool overload: true vouches as the caller
  }
  for (const auto& [tile, h] : trained) REQUIRE(only.model().count(tile) == 2);

  for (RoomAwarenessd* f : {&thesis, &only}) f->update(both, still, estimate, PoseTrust::behaviour);
  CHECK(thesis.rejected_tiles() == 0);
  CHECK(only.rejected_tiles() == static_cast<int>(elsewhere.size()));
  for (const auto& [tile, h] : trained) CHECK(only.model().count(tile) == 3);
  for (const auto& [tile, h] : elsewhere) {
    CHECK_FALSE(only.model().seen(tile));
    CHECK(thesis.model().seen(tile));
  }
  // The caller vouching again, the new tiles are learnt.
  only.update(elsewhere, still, estimate, PoseTrust::caller);
  CHECK(only.rejected_tiles() == 0);
  for (const auto& [tile, h] : elsewhere) CHECK(only.model().count(tile) == 1);
  // Nobody vouching, nothing is learnt and nothing counted as refused.
  only.update(both, still, estimate, PoseTrust::none);
  CHECK(only.rejected_tiles() == 0);
  for (const auto& [tile, h] : elsewhere) CHECK(only.model().count(tile) == 1);
}
