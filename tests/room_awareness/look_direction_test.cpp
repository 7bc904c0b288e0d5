// suggest_look (look_direction.hpp): the head yaw whose view best separates the two most likely twins,
// or "train here" when the model lacks the tiles that would.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "reorient/features/room_awareness/look_direction.hpp"
#include "synthetic_room.hpp"

using namespace reorient;

namespace {

// A 2-fold hall whose every tile looks like its twin except columns 5–7 (polar angles 69°–111°) and
// their twins 18–20; `train_differences` says whether those were trained.
BackgroundModel<double> nearly_symmetric(const Cylinder<double>& c, bool train_differences, std::mt19937& rng) {
  BackgroundModel<double> model(c.tiles(), 10);
  std::vector<ColourHistogram<double>> h(static_cast<std::size_t>(c.tiles()));
  for (int t = 0; t < c.tiles(); ++t) h[static_cast<std::size_t>(t)] = testing::random_histogram<double>(rng);
  for (int t = 0; t < c.tiles(); ++t) {
    const int col = c.column_of(t);
    const bool differs = (col >= 5 && col <= 7) || (col >= 18 && col <= 20);
    if (!differs && col >= 13) h[static_cast<std::size_t>(t)] = h[static_cast<std::size_t>(c.rotate_tile(t, 1, 2))];
    if (differs && !train_differences) continue;
    model.update(t, h[static_cast<std::size_t>(t)]);
  }
  return model;
}

SymmetryEvidence<double> undecided() {
  SymmetryEvidence<double> e(2);
  e.available = true;
  e.confidence = {0.55, 0.45};
  return e;
}

}  // namespace

TEST_CASE("The suggested view is where the two twins' models differ", "[room_awareness][look]") {
  std::mt19937 rng(3);
  const Cylinder<double> c{CylinderParams<double>{}};
  const auto model = nearly_symmetric(c, true, rng);
  // A robot at the centre facing +x: head yaw y looks at polar angle y. The differing regions lie at
  // ±π/2 and separate equally; of the two, the one nearer the current yaw.
  for (const double current : {-1.5, 1.0}) {
    const auto s = suggest_look(c, model, 2, undecided(), Pose2d(0, 0, 0), current, 0.0);
    CHECK_FALSE(s.train_here);
    CHECK(std::abs(s.head_yaw - std::copysign(pi_v<double> / 2, current)) < 0.4);
    CHECK(s.separation > 0.05);
    CHECK(s.twin_a == 0);
    CHECK(s.twin_b == 1);
  }
}

TEST_CASE("Without the tiles that would separate the twins the suggestion is to train", "[room_awareness][look]") {
  std::mt19937 rng(3);
  const Cylinder<double> c{CylinderParams<double>{}};
  const auto model = nearly_symmetric(c, false, rng);
  const auto s = suggest_look(c, model, 2, undecided(), Pose2d(0, 0, 0), 0.3, 0.0);
  CHECK(s.train_here);
  CHECK(s.separation < 0.05);
  CHECK(std::abs(s.head_yaw - pi_v<double> / 2) < 0.4);  // towards the untrained region
}

TEST_CASE("The suggestion stays within the head's limits and checks its inputs", "[room_awareness][look]") {
  std::mt19937 rng(5);
  const Cylinder<double> c{CylinderParams<double>{}};
  const auto model = nearly_symmetric(c, true, rng);
  LookParams<double> p;
  p.yaw_min = -1.0;
  p.yaw_max = 1.0;
  const auto s = suggest_look(c, model, 2, undecided(), Pose2d(0, 0, 0), 0.0, 0.0, CameraMount<double>{}, p);
  CHECK(s.head_yaw >= -1.0);
  CHECK(s.head_yaw <= 1.0);
  CHECK(std::abs(s.head_yaw) > 0.8);  // as near to a differing region as the limits allow (its edge)
  p.candidates = 1;
  CHECK_THROWS_WITH(suggest_look(c, model, 2, undecided(), Pose2d(), 0.0, 0.0, CameraMount<double>{}, p),
                    Catch::Contains("candidates"));
  CHECK_THROWS_WITH(suggest_look(c, model, 3, undecided(), Pose2d(), 0.0, 0.0), Catch::Contains("order"));
}
