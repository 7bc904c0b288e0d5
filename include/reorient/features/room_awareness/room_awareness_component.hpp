#pragma once
/// @file
/// RoomAwarenessComponent: what an optional addition to the thesis' room-awareness can do, as hooks
/// RoomAwareness calls at fixed points of its frame (room_awareness.hpp, steps 1–5). A component
/// overrides the hooks it needs; the others do nothing. The component's parameter struct names it:
///
///   template <class Scalar> struct MyParams {
///     using Component = MyComponent<Scalar>;  // constructible from (const MyParams&, const RoomAwarenessContext<Scalar>&)
///     void validate() const;                  // throws InvalidArgument for bad values
///     bool operator==(const MyParams&) const;
///   };
///
/// and RoomAwarenessParams::components.set(MyParams<double>{...}) switches it on. RoomAwareness never
/// names a component: adding one is its own header, a line of the parameter schema and its docs.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/view_confidence.hpp"
#include "reorient/features/room_awareness/view_filter.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// Who vouches for the pose a frame is learnt at (step 4). The thesis learns every frame either vouches
/// for alike (eq. 3.16–3.17); a component may tell them apart.
enum class PoseTrust : std::uint8_t {
  none,       ///< the frame is not learnt
  caller,     ///< the caller knows the pose (a training phase: placed by hand before the game)
  behaviour,  ///< the behaviour trusts the localization (background training in play, §3.4.3)
};

/// What a component is built against: the feature's group, cylinder and the parameters it shares.
template <class Scalar>
struct RoomAwarenessContext {
  const SymmetryGroup<Scalar>& group;
  const Cylinder<Scalar>& cylinder;
  const ViewFilterParams<Scalar>& filter;
  const ViewConfidenceParams<Scalar>& confidence;
};

template <class Scalar>
class RoomAwarenessComponent {
 public:
  virtual ~RoomAwarenessComponent() = default;
  virtual std::unique_ptr<RoomAwarenessComponent> clone() const = 0;

  /// Step 1: the estimate moved to the previous estimate's k-th twin; re-index what follows the twins.
  virtual void relabel(int /*k*/) {}
  /// Step 2: whether the view motion F^R turns each particle about its nearest twin camera
  /// (twin_aware_motion.hpp) instead of the estimate's. Read once, at construction.
  virtual bool turns_about_twins() const { return false; }
  /// After the view filter's measurement, before training: this frame's perception against the model.
  virtual void observe(const Cylinder<Scalar>& /*cylinder*/, const BackgroundModel<Scalar>& /*model*/,
                       const PerceivedTiles<Scalar>& /*perceived*/) {}
  /// Step 4: whether training `tile` with `h`, at a pose `trust` vouches for (never PoseTrust::none), is
  /// refused.
  virtual bool refuses(const BackgroundModel<Scalar>& /*model*/, int /*tile*/, const ColourHistogram<Scalar>& /*h*/,
                       PoseTrust /*trust*/) const {
    return false;
  }
  /// Step 5: whether the view confidences' evidence may be available this frame.
  virtual bool evidence_open() const { return true; }
  /// Step 5: the component's own evidence, fused next to the view confidences; nullptr for a component
  /// without one. Whether it has one must not change after construction.
  virtual const SymmetryEvidence<Scalar>* own_evidence() const { return nullptr; }
  /// Hysteresis (§3.6.1): the behaviour acted on the confidences.
  virtual void reset() {}
};

/// The clone() of a component that is copyable: `class My : public ComponentBase<My, Scalar>`.
template <class Derived, class Scalar>
class ComponentBase : public RoomAwarenessComponent<Scalar> {
 public:
  std::unique_ptr<RoomAwarenessComponent<Scalar>> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
};

/// The components one RoomAwareness runs, in order; copies clone them, so the feature stays a value.
template <class Scalar>
class RoomAwarenessComponentList {
 public:
  using Pointer = std::unique_ptr<RoomAwarenessComponent<Scalar>>;

  RoomAwarenessComponentList() = default;
  RoomAwarenessComponentList(const RoomAwarenessComponentList& o) { *this = o; }
  RoomAwarenessComponentList(RoomAwarenessComponentList&&) noexcept = default;
  RoomAwarenessComponentList& operator=(const RoomAwarenessComponentList& o) {
    if (this == &o) return *this;
    items_.clear();
    items_.reserve(o.items_.size());
    for (const auto& c : o.items_) items_.push_back(c->clone());
    return *this;
  }
  RoomAwarenessComponentList& operator=(RoomAwarenessComponentList&&) noexcept = default;

  void push_back(Pointer c) { items_.push_back(std::move(c)); }
  void reserve(std::size_t n) { items_.reserve(n); }
  std::size_t size() const { return items_.size(); }
  auto begin() { return items_.begin(); }
  auto end() { return items_.end(); }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  std::vector<Pointer> items_;
};

}  // namespace reorient
