// Twin contrast: the distances of the perception to the model under each twin, and the check that
// makes the room-awareness abstain in a hall that looks the same from the twins.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/twin_contrast.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"
#include "synthetic_room.hpp"

using namespace reorient;
using reorient::testing::perceive_columns;
using reorient::testing::random_histogram;
using reorient::testing::random_room;

namespace {

/// A model of a hall the half turn maps onto itself: tile t and its twin tile hold the same histogram.
BackgroundModel<double> symmetric_room(const Cylinderd& cyl, std::mt19937& rng) {
  BackgroundModel<double> model(cyl.tiles(), 10);
  for (int t = 0; t < cyl.tiles(); ++t) {
    const int twin = cyl.rotate_tile(t, 1, 2);
    model.update(t, t < twin ? random_histogram<double>(rng) : model.mean(twin));
  }
  return model;
}

/// The SPL field's group and a robot on the sideline at (−1.5, −2) facing the field, with its camera's
/// view column on the default cylinder.
struct SidelineRig {
  SymmetryGroupd field{2, Eigen::Vector2d::Zero()};
  CameraView<double> cam{Eigen::Vector3d(-1.5, -2.0, 0.5), 1.5707963267948966, 0.0};
  Cylinderd cyl{CylinderParams<double>{}};
  Pose2d estimate{-1.5, -2.0, 1.5707963267948966};
  int view_column() const { return cyl.tile_at(expected_view_point(cyl, cam)->theta, 1.0) % cyl.columns(); }
};

}  // namespace

TEST_CASE("The twin distances find the twin whose model tiles the perception came from", "[room_awareness][contrast]") {
  const Cylinderd cyl(CylinderParams<double>{});
  std::mt19937 rng(3);
  const BackgroundModel<double> room = random_room(cyl, rng);
  std::vector<double> d;
  // The camera looks at column 4; an estimate on the twin labels what it sees as column 4 + 13.
  const auto wrong = perceive_columns(cyl, room, 4, 4 + 13, 0.002, rng);
  twin_distances(cyl, room, wrong, 2, ViewDistanceParams<double>{}, 3, d);
  REQUIRE(d.size() == 2);
  CHECK(d[1] < d[0]);
  CHECK(twin_contrast(d, 0.2) > 0.2);  // above the gate ours.yaml uses
  const auto right = perceive_columns(cyl, room, 4, 4, 0.002, rng);
  twin_distances(cyl, room, right, 2, ViewDistanceParams<double>{}, 3, d);
  CHECK(d[0] < d[1]);
}

TEST_CASE("A hall that looks the same from both twins has no contrast", "[room_awareness][contrast]") {
  const Cylinderd cyl(CylinderParams<double>{});
  std::mt19937 rng(5);
  const BackgroundModel<double> room = symmetric_room(cyl, rng);
  std::vector<double> d;
  const auto seen = perceive_columns(cyl, room, 7, 7 + 13, 0.002, rng);
  twin_distances(cyl, room, seen, 2, ViewDistanceParams<double>{}, 3, d);
  CHECK(d[0] == Approx(d[1]).margin(1e-12));
  CHECK(twin_contrast(d, 0.2) < 1e-9);
}

TEST_CASE("The contrast is a permutation-invariant number in 0 to 1 that the floor only lowers",
          "[room_awareness][contrast]") {
  rc::prop("contrast laws", [] {
    const auto n = *rc::gen::inRange<std::size_t>(2, 7);
    const auto raw = *rc::gen::container<std::vector<int>>(n, rc::gen::inRange(0, 100000));
    std::vector<double> d;
    for (int v : raw) d.push_back(v / 50000.0);
    const double floor = *rc::gen::inRange(0, 1000) / 1000.0;
    const double k = twin_contrast(d, floor);
    RC_ASSERT(k >= 0.0);
    RC_ASSERT(k <= 1.0);
    std::vector<double> p = d;
    std::reverse(p.begin(), p.end());
    RC_ASSERT(twin_contrast(p, floor) == k);
    RC_ASSERT(twin_contrast(d, floor + 0.5) <= k);
    std::vector<double> equal(n, d[0]);
    RC_ASSERT(twin_contrast(equal, floor) == 0.0);
  });
  CHECK(twin_contrast(std::vector<double>{0.1}, 0.2) == 0.0);  // n = 1: nothing to tell apart
  CHECK(twin_contrast(std::vector<double>{0.1, std::numeric_limits<double>::infinity()}, 0.2) == 0.0);
}

TEST_CASE("Unseen twin tiles cost the unseen penalty or are skipped as the view distance says",
          "[room_awareness][contrast]") {
  const Cylinderd cyl(CylinderParams<double>{});
  std::mt19937 rng(9);
  BackgroundModel<double> half(cyl.tiles(), 10);  // only columns 0…12 trained, as by a robot that stood still
  for (int t = 0; t < cyl.tiles(); ++t)
    if (cyl.column_of(t) <= 12) half.update(t, random_histogram<double>(rng));
  const auto seen = perceive_columns(cyl, half, 5, 5 + 13, 0.002, rng);
  std::vector<double> d;
  ViewDistanceParams<double> p;
  twin_distances(cyl, half, seen, 2, p, 3, d);
  CHECK(d[0] == Approx(p.unseen_penalty));
  CHECK(d[1] < 0.01);
  p.unseen = UnseenTiles::skip;
  twin_distances(cyl, half, seen, 2, p, 3, d);
  CHECK(d[0] == std::numeric_limits<double>::infinity());
  CHECK(twin_contrast(d, 0.2) == 0.0);
}

TEST_CASE("With truncated tile distances one tile that matches the twin's model cannot outvote the rest",
          "[room_awareness][contrast]") {
  const Cylinderd cyl(CylinderParams<double>{});
  std::mt19937 rng(13);
  // The estimate is right and sees columns 3…5. One of those tiles was trained while something stood in
  // front of the wall (one colour), its twin tile shows the bare wall (another colour), and so does the
  // view now: that tile alone says "twin" — by far more than the others say "estimate".
  const int odd = cyl.tile(0, 3), odd_twin = cyl.rotate_tile(odd, 1, 2);
  ColourHistogram<double> occluder = ColourHistogram<double>::Zero(), wall = ColourHistogram<double>::Zero();
  occluder[2] = 1.0;
  wall[9] = 1.0;
  BackgroundModel<double> room(cyl.tiles(), 10);
  for (int t = 0; t < cyl.tiles(); ++t)
    room.update(t, t == odd ? occluder : t == odd_twin ? wall : random_histogram<double>(rng));
  auto seen = perceive_columns(cyl, room, 4, 4, 0.002, rng);
  REQUIRE(seen.front().first == odd);
  seen.front().second = wall;
  double closest_other_twin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < seen.size(); ++i)
    closest_other_twin = std::min(closest_other_twin,
                                  ssd_distance(room.mean(cyl.rotate_tile(seen[i].first, 1, 2)), seen[i].second));
  std::vector<double> plain, truncated;
  twin_distances(cyl, room, seen, 2, ViewDistanceParams<double>{}, 3, plain);
  CHECK(plain[1] < plain[0]);  // the mean lets the one tile decide
  twin_distances(cyl, room, seen, 2, ViewDistanceParams<double>{}, 3, truncated, closest_other_twin / 2);
  CHECK(truncated[0] < truncated[1]);
}

TEST_CASE("Truncation bounds each tile's share of a twin distance and an infinite bound changes nothing",
          "[room_awareness][contrast]") {
  rc::prop("truncated twin distances", [] {
    const Cylinderd cyl(CylinderParams<double>{});
    std::mt19937 rng(*rc::gen::inRange(0, 100000));
    const BackgroundModel<double> room = random_room(cyl, rng);
    const int column = *rc::gen::inRange(0, cyl.columns());
    const int label = *rc::gen::inRange(0, cyl.columns());
    auto seen = perceive_columns(cyl, room, column, label, 0.01, rng);
    // Any one tile may be replaced by anything at all.
    const auto k = *rc::gen::inRange<std::size_t>(0, seen.size());
    seen[k].second = random_histogram<double>(rng);
    const double cap = *rc::gen::inRange(1, 2000) / 1000.0;
    std::vector<double> plain, truncated, unbounded;
    twin_distances(cyl, room, seen, 2, ViewDistanceParams<double>{}, 3, plain);
    twin_distances(cyl, room, seen, 2, ViewDistanceParams<double>{}, 3, truncated, cap);
    twin_distances(cyl, room, seen, 2, ViewDistanceParams<double>{}, 3, unbounded,
                   std::numeric_limits<double>::infinity());
    RC_ASSERT(unbounded == plain);
    auto others = seen;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(k));
    std::vector<double> rest;
    twin_distances(cyl, room, others, 2, ViewDistanceParams<double>{}, 1, rest, cap);
    const double count = static_cast<double>(seen.size());
    for (std::size_t m = 0; m < 2; ++m) {
      RC_ASSERT(truncated[m] <= plain[m] + 1e-12);
      RC_ASSERT(truncated[m] <= cap + 1e-12);
      // Whatever the replaced tile shows, the distance moves by at most cap / count from the others'.
      RC_ASSERT(std::abs(truncated[m] - rest[m] * (count - 1) / count) <= cap / count + 1e-12);
    }
  });
}

TEST_CASE("With the twin-contrast gate the room-awareness abstains in a symmetric hall and not in an asymmetric one",
          "[room_awareness][contrast]") {
  const SidelineRig rig;
  const auto& [field, cam, cyl, estimate] = rig;
  const int view_column = rig.view_column();
  for (const bool symmetric : {true, false}) {
    std::mt19937 rng(11);
    const BackgroundModel<double> room = symmetric ? symmetric_room(cyl, rng) : random_room(cyl, rng);
    RoomAwarenessParams<double> p;
    p.components.set(TwinContrastParams<double>{}).gate = TwinContrastGateParams<double>{0.2};
    RoomAwarenessd feature(field, p);
    feature.set_model(room);
    bool available = false;
    for (int k = 0; k < 30; ++k) {
      // The truth looks at the twin's column: the estimate is on the wrong twin.
      const auto seen = perceive_columns(cyl, room, view_column + 13, view_column, 0.002, rng);
      available = feature.update(seen, CameraMotion<double>::stationary(cam), estimate, false).available;
    }
    CHECK(available == !symmetric);
    REQUIRE(feature.component<TwinContrastMonitor<double>>() != nullptr);
    if (symmetric) CHECK(feature.component<TwinContrastMonitor<double>>()->contrast() < 0.05);
    else CHECK(feature.component<TwinContrastMonitor<double>>()->contrast() > 0.2);
  }
  RoomAwarenessParams<double> bad;
  bad.components.set(TwinContrastParams<double>{}).gate = TwinContrastGateParams<double>{1.5};
  CHECK_THROWS_WITH(RoomAwarenessd(field, bad), Catch::Contains("open_at"));
  bad = RoomAwarenessParams<double>{};
  bad.components.set(TwinContrastParams<double>{}).floor = -1;
  CHECK_THROWS_WITH(RoomAwarenessd(field, bad), Catch::Contains("floor"));
  // Absent, the feature computes no contrast at all and never holds its evidence back.
  CHECK(RoomAwarenessd(field, RoomAwarenessParams<double>{}).component<TwinContrastMonitor<double>>() == nullptr);
}

TEST_CASE("The contrast evidence points at the twin the perception came from and follows a relabel",
          "[room_awareness][contrast]") {
  const SidelineRig rig;
  const auto& [field, cam, cyl, estimate] = rig;
  const int view_column = rig.view_column();
  std::mt19937 rng(13);
  const BackgroundModel<double> room = random_room(cyl, rng);
  RoomAwarenessParams<double> p;
  TwinContrastParams<double>& contrast = p.components.set(TwinContrastParams<double>{});
  contrast.gate = TwinContrastGateParams<double>{0.2};
  contrast.evidence = ContrastEvidenceParams<double>{0.05};
  RoomAwarenessd feature(field, p);
  feature.set_model(room);
  const auto contrast_evidence = [&]() -> const SymmetryEvidence<double>& { return feature.component<TwinContrastMonitor<double>>()->evidence(); };
  CHECK_FALSE(contrast_evidence().available);
  for (int k = 0; k < 20; ++k)
    feature.update(perceive_columns(cyl, room, view_column + 13, view_column, 0.002, rng),
                   CameraMotion<double>::stationary(cam), estimate, false);
  REQUIRE(contrast_evidence().available);
  CHECK(contrast_evidence().confidence[1] > 0.9);  // the truth is the estimate's twin
  // The feature hands both evidences on, view confidences first.
  REQUIRE(feature.evidences().size() == 2);
  CHECK(feature.evidences()[1].confidence == contrast_evidence().confidence);
  CHECK(feature.evidences()[0].confidence == feature.last_evidence().confidence);
  // The estimate jumps to its twin (a flip): the same distances now say "you are right".
  const Pose2d flipped = field.apply(1, estimate);
  const CameraView<double> flipped_cam{Eigen::Vector3d(1.5, 2.0, 0.5), -1.5707963267948966, 0.0};
  feature.update(perceive_columns(cyl, room, view_column + 13, view_column + 13, 0.002, rng),
                 CameraMotion<double>::stationary(flipped_cam), flipped, false);
  CHECK(contrast_evidence().confidence[0] > 0.9);
  feature.reset_confidences();
  CHECK_FALSE(contrast_evidence().available);
  p.components.get<TwinContrastParams<double>>()->evidence->temperature = -0.1;
  CHECK_THROWS_WITH(RoomAwarenessd(field, p), Catch::Contains("temperature"));
  // Without its evidence part the component adds no evidence of its own.
  p.components.get<TwinContrastParams<double>>()->evidence.reset();
  RoomAwarenessd gated(field, p);
  gated.set_model(room);
  gated.update(perceive_columns(cyl, room, view_column, view_column, 0.002, rng), CameraMotion<double>::stationary(cam),
               estimate, false);
  CHECK(gated.evidences().size() == 1);
}

TEST_CASE("Training rejects views that contradict an established tile and learns those that do not",
          "[room_awareness][contrast]") {
  const SidelineRig rig;
  const auto& [field, cam, cyl, estimate] = rig;
  std::mt19937 rng(17);
  const BackgroundModel<double> room = random_room(cyl, rng);
  RoomAwarenessParams<double> p;
  // Synthetic tiles are only about 0.08 apart in SSD (flat random histograms), real halls 0.2–1: the
  // threshold sits between the noise of a right view and the synthetic tiles' spacing.
  p.components.set(TrainingGuardParams<double>{0.04, 3});
  RoomAwarenessd feature(field, p);
  BackgroundModel<double> established(cyl.tiles(), p.model_window);
  for (int k = 0; k < 3; ++k)
    for (int t = 0; t < cyl.tiles(); ++t) established.update(t, room.mean(t));
  feature.set_model(established);
  const int column = 5;
  // The right view of column 5 (a little noise): learnt.
  auto right = perceive_columns(cyl, room, column, column, 0.002, rng);
  feature.update(right, CameraMotion<double>::stationary(cam), estimate, true);
  CHECK(feature.rejected_tiles() == 0);
  CHECK(feature.model().count(right.front().first) == 4);
  // The twin's view labelled as column 5 (a wrong pose): every tile contradicts the model, none is learnt.
  auto wrong = perceive_columns(cyl, room, column + 13, column, 0.002, rng);
  for (const auto& [tile, h] : wrong) REQUIRE(ssd_distance(room.mean(tile), h) > 0.04);
  feature.update(wrong, CameraMotion<double>::stationary(cam), estimate, true);
  CHECK(feature.rejected_tiles() == static_cast<int>(wrong.size()));
  CHECK(feature.model().count(wrong.front().first) == 4);
  // Without the guard, the same view is learnt as the thesis does.
  RoomAwarenessd plain(field, RoomAwarenessParams<double>{});
  plain.set_model(established);
  plain.update(wrong, CameraMotion<double>::stationary(cam), estimate, true);
  CHECK(plain.rejected_tiles() == 0);
  CHECK(plain.model().count(wrong.front().first) == 4);
  p.components.get<TrainingGuardParams<double>>()->max_distance = -1;
  CHECK_THROWS_WITH(RoomAwarenessd(field, p), Catch::Contains("max_distance"));
}
