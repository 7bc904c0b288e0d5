#pragma once
// What the SPL sensor model's property tests share: a random pose on the field and the relative
// tolerance its likelihoods are compared with.

#include <algorithm>
#include <cmath>

#include <rapidcheck.h>

#include "reorient/geometry/angle.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/world/spl_field.hpp"
#include "support/generators.hpp"

namespace reorient::testing {

/// |a − b| within `rel` of the larger magnitude, or of 1 near zero.
inline bool relative_equal(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

/// A random pose on the field (not only on the carpet border).
inline rc::Gen<Pose2d> field_pose(const SplFieldDimensions& d) {
  return rc::gen::apply([](double x, double y, double th) { return Pose2d(x, y, th); },
                        scalar_in(-d.field_length / 2, d.field_length / 2),
                        scalar_in(-d.field_width / 2, d.field_width / 2), scalar_in(-pi_v<double>, pi_v<double>));
}

}  // namespace reorient::testing
