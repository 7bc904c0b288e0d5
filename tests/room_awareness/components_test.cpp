// The component interface of RoomAwareness: a component written outside the library is built from its
// parameters, its hooks are called at their steps, and the parameter set behaves as a value.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"
#include "synthetic_room.hpp"

using namespace reorient;
using reorient::testing::perceive_columns;
using reorient::testing::random_room;

namespace {

template <class Scalar>
class Probe;

/// A component the library does not know: it votes for one twin, may hold the view evidence back,
/// refuses training of even tiles, and counts the calls of its hooks.
template <class Scalar>
struct ProbeParams {
  using Component = Probe<Scalar>;
  int favoured{1};
  bool close_view_evidence{false};

  void validate() const {
    REORIENT_CHECK(favoured >= 0, "ProbeParams: favoured must be >= 0, got ", favoured);
  }
  bool operator==(const ProbeParams& o) const {
    return favoured == o.favoured && close_view_evidence == o.close_view_evidence;
  }
};

template <class Scalar>
class Probe : public ComponentBase<Probe<Scalar>, Scalar> {
 public:
  Probe(const ProbeParams<Scalar>& p, const RoomAwarenessContext<Scalar>& c) : params_(p), vote_(c.group.order()) {
    vote_.confidence.assign(static_cast<std::size_t>(c.group.order()), Scalar(0));
    vote_.confidence[static_cast<std::size_t>(p.favoured)] = Scalar(1);
    vote_.available = true;
  }
  void relabel(int k) override { relabelled.push_back(k); }
  void observe(const Cylinder<Scalar>&, const BackgroundModel<Scalar>&, const PerceivedTiles<Scalar>& seen) override {
    observed += static_cast<int>(seen.size());
  }
  bool refuses(const BackgroundModel<Scalar>&, int tile, const ColourHistogram<Scalar>&, PoseTrust) const override {
    return tile % 2 == 0;
  }
  bool evidence_open() const override { return !params_.close_view_evidence; }
  const SymmetryEvidence<Scalar>* own_evidence() const override { return &vote_; }
  void reset() override { ++resets; }

  std::vector<int> relabelled;
  int observed{0};
  int resets{0};

 private:
  ProbeParams<Scalar> params_;
  SymmetryEvidence<Scalar> vote_;
};

struct Rig {
  SymmetryGroupd field{2, Eigen::Vector2d::Zero()};
  CameraView<double> cam{Eigen::Vector3d(-1.5, -2.0, 0.5), 1.5707963267948966, 0.0};
  Cylinderd cyl{CylinderParams<double>{}};
  Pose2d estimate{-1.5, -2.0, 1.5707963267948966};
};

}  // namespace

TEST_CASE("A component from outside the library runs through the hooks at its steps", "[room_awareness][components]") {
  const Rig rig;
  std::mt19937 rng(5);
  const BackgroundModel<double> room = random_room(rig.cyl, rng);
  RoomAwarenessParams<double> p;
  p.min_trained_fraction = 0;
  p.components.set(ProbeParams<double>{});
  RoomAwarenessd feature(rig.field, p);
  const Probe<double>* probe = feature.component<Probe<double>>();
  REQUIRE(probe != nullptr);
  CHECK(feature.component<TwinContrastMonitor<double>>() == nullptr);
  const auto seen = perceive_columns(rig.cyl, room, 5, 5, 0.002, rng);
  int even = 0;
  for (const auto& [tile, h] : seen) even += tile % 2 == 0 ? 1 : 0;
  REQUIRE(even > 0);
  REQUIRE(even < static_cast<int>(seen.size()));

  feature.update(seen, CameraMotion<double>::stationary(rig.cam), rig.estimate, true);
  CHECK(probe->observed == static_cast<int>(seen.size()));
  // Step 4: refused tiles are counted and not learnt, the others are.
  CHECK(feature.rejected_tiles() == even);
  for (const auto& [tile, h] : seen) CHECK(feature.model().seen(tile) == (tile % 2 != 0));
  // Step 5: its own evidence follows the view confidences' in the list to be fused.
  REQUIRE(feature.evidences().size() == 2);
  CHECK(feature.evidences()[1].confidence == std::vector<double>{0.0, 1.0});
  CHECK(feature.evidences()[1].available);
  // Step 1: the estimate moved to its twin.
  feature.update(seen, CameraMotion<double>::stationary(rig.cam), rig.field.apply(1, rig.estimate), false);
  CHECK(probe->relabelled == std::vector<int>{1});
  feature.reset_confidences();
  CHECK(probe->resets == 1);

  // A copy runs its own clone of the component.
  RoomAwarenessd copy = feature;
  copy.update(seen, CameraMotion<double>::stationary(rig.cam), rig.estimate, false);
  CHECK(copy.component<Probe<double>>()->observed == 3 * static_cast<int>(seen.size()));
  CHECK(probe->observed == 2 * static_cast<int>(seen.size()));
}

TEST_CASE("A component can hold the view confidences' evidence back", "[room_awareness][components]") {
  const Rig rig;
  std::mt19937 rng(6);
  const BackgroundModel<double> room = random_room(rig.cyl, rng);
  RoomAwarenessParams<double> p;
  p.min_trained_fraction = 0;
  RoomAwarenessd open(rig.field, p);
  p.components.set(ProbeParams<double>{0, true});
  RoomAwarenessd closed(rig.field, p);
  open.set_model(room);
  closed.set_model(room);
  const auto seen = perceive_columns(rig.cyl, room, 5, 5, 0.002, rng);
  CHECK(open.update(seen, CameraMotion<double>::stationary(rig.cam), rig.estimate, false).available);
  CHECK_FALSE(closed.update(seen, CameraMotion<double>::stationary(rig.cam), rig.estimate, false).available);
  CHECK(closed.evidences()[1].confidence == std::vector<double>{1.0, 0.0});
}

TEST_CASE("The component set is a value: set replaces, erase removes, order does not matter",
          "[room_awareness][components]") {
  RoomAwarenessComponents<double> a;
  CHECK(a.empty());
  a.set(TrainingGuardParams<double>{0.1, 5});
  a.set(ProbeParams<double>{});
  a.set(TrainingGuardParams<double>{0.2, 5});  // replaces, keeps its place
  REQUIRE(a.size() == 2);
  CHECK(a.get<TrainingGuardParams<double>>()->max_distance == 0.2);
  CHECK(a.get<TwinContrastParams<double>>() == nullptr);

  RoomAwarenessComponents<double> b;
  b.set(ProbeParams<double>{});
  b.set(TrainingGuardParams<double>{0.2, 5});
  CHECK(a == b);
  b.get<ProbeParams<double>>()->favoured = 0;
  CHECK(a != b);

  RoomAwarenessComponents<double> c = a;  // a deep copy
  c.get<TrainingGuardParams<double>>()->min_count = 9;
  CHECK(a.get<TrainingGuardParams<double>>()->min_count == 5);
  CHECK(c.erase<TrainingGuardParams<double>>());
  CHECK_FALSE(c.erase<TrainingGuardParams<double>>());
  CHECK(c.size() == 1);

  a.get<ProbeParams<double>>()->favoured = -1;
  CHECK_THROWS_WITH(a.validate(), Catch::Contains("ProbeParams: favoured must be >= 0, got -1"));
  RoomAwarenessParams<double> p;
  p.components = a;
  CHECK_THROWS_WITH(RoomAwarenessd(SymmetryGroupd(2, Eigen::Vector2d::Zero()), p), Catch::Contains("favoured"));
}
