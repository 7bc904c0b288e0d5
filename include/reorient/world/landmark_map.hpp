#pragma once
/// @file
/// LandmarkMap: labelled point landmarks and the walkable floor polygon — the map a landmark localizer
/// localizes against (LandmarkSensorModel) and the simulator draws its percepts from.
///
/// This is the world of arenas whose features are discrete objects rather than painted lines: pillars,
/// wall corners, beacons. Landmarks carry a class (an int, 0 … class_count − 1) but no identity within
/// their class: the six pillars of a hexagonal arena all look alike, which is exactly what makes the
/// arena C6-symmetric for a robot. World frame, metres.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "reorient/error.hpp"

namespace reorient {

/// One point landmark of a map, world frame [m], with its class.
template <class Scalar>
struct Landmark {
  Eigen::Matrix<Scalar, 2, 1> position{Eigen::Matrix<Scalar, 2, 1>::Zero()};
  int label{0};
};

/// Point landmarks with class labels, and the walkable region (the floor) as a simple polygon.
///
/// Classes are ints in [0, class_count()); class_names() optionally names them (index = class), e.g.
/// {"pillar", "corner"}. The floor is a simple polygon of ≥ 3 vertices in either orientation (stored
/// counter-clockwise); contains() is true on the floor, boundary included up to rounding.
template <class Scalar>
class LandmarkMap {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  LandmarkMap() = default;

  /// Throws InvalidArgument (see validate()) on an empty landmark list, a non-finite coordinate, a
  /// negative class, a floor with fewer than 3 vertices or zero area, or more names than classes allow.
  LandmarkMap(std::vector<Landmark<Scalar>> landmarks, std::vector<Vector2> floor,
              std::vector<std::string> class_names = {})
      : landmarks_(std::move(landmarks)), floor_(std::move(floor)), names_(std::move(class_names)) {
    if (signed_area(floor_) < Scalar(0)) std::reverse(floor_.begin(), floor_.end());
    class_count_ = static_cast<int>(names_.size());
    for (const auto& l : landmarks_)
      if (l.label + 1 > class_count_) class_count_ = l.label + 1;
    validate();
  }

  const std::vector<Landmark<Scalar>>& landmarks() const { return landmarks_; }
  /// The floor polygon, counter-clockwise.
  const std::vector<Vector2>& floor() const { return floor_; }
  const std::vector<std::string>& class_names() const { return names_; }
  /// 1 + the largest class in use, at least the number of names.
  int class_count() const { return class_count_; }
  bool empty() const { return landmarks_.empty(); }

  /// Is `p` on the floor? (Crossing-number test; 0 for a non-finite point.)
  bool contains(const Vector2& p) const {
    if (!p.allFinite()) return false;
    bool inside = false;
    const std::size_t n = floor_.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vector2& a = floor_[i];
      const Vector2& b = floor_[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        inside = !inside;
    }
    return inside;
  }

  /// Throws InvalidArgument naming the first violated invariant.
  void validate() const {
    REORIENT_CHECK(!landmarks_.empty(), "LandmarkMap: landmarks must not be empty");
    for (std::size_t i = 0; i < landmarks_.size(); ++i) {
      REORIENT_CHECK(landmarks_[i].position.allFinite(), "LandmarkMap: landmark ", i, " position must be finite");
      REORIENT_CHECK(landmarks_[i].label >= 0, "LandmarkMap: landmark ", i, " label must be >= 0, got ",
                     landmarks_[i].label);
    }
    REORIENT_CHECK(floor_.size() >= 3, "LandmarkMap: floor must have at least 3 vertices, got ", floor_.size());
    for (std::size_t i = 0; i < floor_.size(); ++i)
      REORIENT_CHECK(floor_[i].allFinite(), "LandmarkMap: floor vertex ", i, " must be finite");
    using std::abs;
    REORIENT_CHECK(abs(signed_area(floor_)) > Scalar(0), "LandmarkMap: floor must have a non-zero area");
  }

  /// Shoelace area, positive for counter-clockwise rings.
  static Scalar signed_area(const std::vector<Vector2>& ring) {
    Scalar a(0);
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2& p = ring[i];
      const Vector2& q = ring[(i + 1) % n];
      a += p.x() * q.y() - q.x() * p.y();
    }
    return a / Scalar(2);
  }

 private:
  std::vector<Landmark<Scalar>> landmarks_;
  std::vector<Vector2> floor_;
  std::vector<std::string> names_;
  int class_count_{0};
};

}  // namespace reorient
