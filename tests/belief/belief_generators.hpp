#pragma once
// RapidCheck generators for beliefs: hypotheses scattered tightly around chosen twins of a base pose.

#include <vector>

#include <rapidcheck.h>

#include "reorient/belief/particle_traits.hpp"
#include "reorient/symmetry/symmetry_group.hpp"
#include "support/generators.hpp"

namespace reorient::testing {

template <class Scalar>
struct ClusteredBelief {
  SymmetryGroup<Scalar> group;
  Pose2<Scalar> estimate;
  std::vector<Particle<Scalar>> particles;
  std::vector<int> twin;  ///< the reflection each particle was drawn around
};

/// n ≤ 12, a base pose anywhere (also on the centre), 1–40 particles within 5 cm / 0.05 rad of g_m·base
/// for random m; positive weights. Twins are then ≥ 2π/12 rad apart, far beyond the scatter, so the
/// reflection each particle belongs to is known.
template <class Scalar>
rc::Gen<ClusteredBelief<Scalar>> clustered_belief(bool on_center = false) {
  return rc::gen::exec([on_center] {
    ClusteredBelief<Scalar> b;
    b.group = *group_up_to<Scalar>(12, 5);
    const Pose2<Scalar> base = *pose_in<Scalar>(8);
    b.estimate = on_center ? Pose2<Scalar>(b.group.center(), base.heading()) : base;
    const int count = *rc::gen::inRange(1, 41);
    for (int i = 0; i < count; ++i) {
      const int m = *rc::gen::inRange(0, b.group.order());
      const Pose2<Scalar> offset(*scalar_in<Scalar>(-0.05, 0.05), *scalar_in<Scalar>(-0.05, 0.05),
                                 *scalar_in<Scalar>(-0.05, 0.05));
      b.particles.push_back({b.group.apply(m, b.estimate * offset), *scalar_in<Scalar>(0.01, 1)});
      b.twin.push_back(m);
    }
    return b;
  });
}

}  // namespace reorient::testing
