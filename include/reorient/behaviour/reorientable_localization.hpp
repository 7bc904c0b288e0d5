#pragma once
/// @file
/// The named requirements ReorientableLocalization: what ReorientingLocalization<L> asks of its
/// localization L (C++17 detection traits, not a base class), and check_reorientable_localization<L>(),
/// which names each missing member in its own static_assert message.
///
/// ReorientingLocalization wires a localizer to the room-awareness and the ReorientationController (thesis
/// §3.7): it steps the filter, reads its estimate and belief, gates its sensor resetting (§3.6.2) and
/// applies the reorientation commands (§3.3). MonteCarloLocalization<S, Motion, Sensor> is the reference
/// model; a team's own filter is another once it offers these expressions. For a type L, `l` an L,
/// `cl` a const L, S = scalar_of<L::Belief>, a generator `g` (Rng&, std::mt19937 for the check),
/// `delta` a Pose2<S>, `z` a const Percepts& and `gate` an EvidenceInjectionGate<S> rvalue:
///
///   L::Belief                        the particle container: a range whose elements have ParticleTraits
///                                    (particle_traits.hpp); S, float or double, is their scalar
///   cl.symmetry_group()              convertible to const SymmetryGroup<S>&: the map's symmetry, the
///                                    twins the feature and the controller reason about
///   cl.estimate()                    convertible to ParticleCluster<S>: the pose estimate (its .pose,
///                                    .weight, .covariance feed the controller's localization quality)
///   cl.particles()                   convertible to const L::Belief&: the belief, split by twin for the
///                                    controller's twin weight (split_by_twin, twin_weights)
///   l.step(delta, z, g)              one filter cycle on odometry `delta` and percepts `z`; the result
///                                    is ignored. Checked per Percepts and Rng by cycle()
///   l.set_injection_hook(gate)       every hypothesis the filter injects is shown to the gate, which
///                                    returns the twin m to move it to, or nullopt to veto it (§3.6.2)
///   l.clear_injection_hook()         injection ungated (goal identity unknown)
///   l.flip(m)                        reorientation command flip(m), m ∈ [1, n): the estimate's cluster
///                                    moves to its m-th twin (§3.3); the result is ignored
///   l.purge()                        reorientation command purge: only the estimate's own twin cluster
///                                    is kept (§3.3)
///   l.reset_orientation(g)           after a fall: positions kept, headings lost (§3.3)
///   l.initialize_around(poses, sxy, sth, g)
///                                    re-placement: the belief becomes clouds around `poses` (a const
///                                    std::vector<Pose2<S>>&) with S spreads sxy [m] and sth [rad]
///   L(std::move(l))                  L is move constructible (ReorientingLocalization owns its copy)
///
/// is_reorientable_localization<L, Rng> is true when all but l.step hold (step depends on the percept
/// type, known only per cycle; localization_has_step<L, Percepts, Rng> detects it).

#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "reorient/behaviour/injection_gates.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/particle_traits.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace reorient {

/// The scalar of a localization: that of its belief's particles.
template <class L>
using localization_scalar_t = scalar_of<typename L::Belief>;

/// L::Belief exists and its particles have ParticleTraits of a floating-point scalar.
template <class L, class = void>
struct localization_has_belief : std::false_type {};
template <class L>
struct localization_has_belief<L, std::void_t<localization_scalar_t<L>>>
    : std::is_floating_point<localization_scalar_t<L>> {};

/// cl.symmetry_group() is convertible to const SymmetryGroup<S>&.
template <class L, class = void>
struct localization_has_symmetry_group : std::false_type {};
template <class L>
struct localization_has_symmetry_group<
    L, std::void_t<decltype(std::declval<const L&>().symmetry_group()), localization_scalar_t<L>>>
    : std::is_convertible<decltype(std::declval<const L&>().symmetry_group()),
                          const SymmetryGroup<localization_scalar_t<L>>&> {};

/// cl.estimate() is convertible to ParticleCluster<S>.
template <class L, class = void>
struct localization_has_estimate : std::false_type {};
template <class L>
struct localization_has_estimate<L,
                                 std::void_t<decltype(std::declval<const L&>().estimate()), localization_scalar_t<L>>>
    : std::is_convertible<decltype(std::declval<const L&>().estimate()), ParticleCluster<localization_scalar_t<L>>> {};

/// cl.particles() is convertible to const L::Belief&.
template <class L, class = void>
struct localization_has_particles : std::false_type {};
template <class L>
struct localization_has_particles<L, std::void_t<decltype(std::declval<const L&>().particles()), typename L::Belief>>
    : std::is_convertible<decltype(std::declval<const L&>().particles()), const typename L::Belief&> {};

/// l.step(delta, z, g) is valid for delta a const Pose2<S>&, z a const Percepts&, g an Rng&.
template <class L, class Percepts, class Rng, class = void>
struct localization_has_step : std::false_type {};
template <class L, class Percepts, class Rng>
struct localization_has_step<
    L, Percepts, Rng,
    std::void_t<decltype(std::declval<L&>().step(std::declval<const Pose2<localization_scalar_t<L>>&>(),
                                                 std::declval<const Percepts&>(), std::declval<Rng&>()))>>
    : std::true_type {};

/// l.set_injection_hook(gate) is valid for an EvidenceInjectionGate<S> rvalue.
template <class L, class = void>
struct localization_has_set_injection_hook : std::false_type {};
template <class L>
struct localization_has_set_injection_hook<L, std::void_t<decltype(std::declval<L&>().set_injection_hook(
                                                  std::declval<EvidenceInjectionGate<localization_scalar_t<L>>>()))>>
    : std::true_type {};

/// l.clear_injection_hook() is valid.
template <class L, class = void>
struct localization_has_clear_injection_hook : std::false_type {};
template <class L>
struct localization_has_clear_injection_hook<L, std::void_t<decltype(std::declval<L&>().clear_injection_hook())>>
    : std::true_type {};

/// l.flip(m) is valid for an int m.
template <class L, class = void>
struct localization_has_flip : std::false_type {};
template <class L>
struct localization_has_flip<L, std::void_t<decltype(std::declval<L&>().flip(std::declval<int>()))>> : std::true_type {
};

/// l.purge() is valid.
template <class L, class = void>
struct localization_has_purge : std::false_type {};
template <class L>
struct localization_has_purge<L, std::void_t<decltype(std::declval<L&>().purge())>> : std::true_type {};

/// l.reset_orientation(g) is valid for g an Rng&.
template <class L, class Rng, class = void>
struct localization_has_reset_orientation : std::false_type {};
template <class L, class Rng>
struct localization_has_reset_orientation<
    L, Rng, std::void_t<decltype(std::declval<L&>().reset_orientation(std::declval<Rng&>()))>> : std::true_type {};

/// l.initialize_around(poses, sxy, sth, g) is valid for a const std::vector<Pose2<S>>&, two S and an Rng&.
template <class L, class Rng, class = void>
struct localization_has_initialize_around : std::false_type {};
template <class L, class Rng>
struct localization_has_initialize_around<
    L, Rng,
    std::void_t<decltype(std::declval<L&>().initialize_around(
        std::declval<const std::vector<Pose2<localization_scalar_t<L>>>&>(), std::declval<localization_scalar_t<L>>(),
        std::declval<localization_scalar_t<L>>(), std::declval<Rng&>()))>> : std::true_type {};

template <class L, class Percepts, class Rng>
inline constexpr bool localization_has_step_v = localization_has_step<L, Percepts, Rng>::value;

/// Detection of the ReorientableLocalization requirements (file comment), l.step aside.
template <class L, class Rng = std::mt19937>
struct is_reorientable_localization
    : std::conjunction<localization_has_belief<L>, localization_has_symmetry_group<L>, localization_has_estimate<L>,
                       localization_has_particles<L>, localization_has_set_injection_hook<L>,
                       localization_has_clear_injection_hook<L>, localization_has_flip<L>, localization_has_purge<L>,
                       localization_has_reset_orientation<L, Rng>, localization_has_initialize_around<L, Rng>,
                       std::is_move_constructible<L>> {};

template <class L, class Rng = std::mt19937>
inline constexpr bool is_reorientable_localization_v = is_reorientable_localization<L, Rng>::value;

/// Checks the ReorientableLocalization requirements (l.step aside) with one readable compile error per
/// missing expression; returns is_reorientable_localization_v<L, Rng>. Use it as
/// static_assert(check_reorientable_localization<L>()).
template <class L, class Rng = std::mt19937>
constexpr bool check_reorientable_localization() {
  static_assert(localization_has_belief<L>::value,
                "ReorientableLocalization: L::Belief must be a range of particles with ParticleTraits "
                "(particle_traits.hpp) of a floating-point Scalar");
  if constexpr (localization_has_belief<L>::value) {
    static_assert(localization_has_symmetry_group<L>::value,
                  "ReorientableLocalization: needs cl.symmetry_group() -> const SymmetryGroup<Scalar>&");
    static_assert(localization_has_estimate<L>::value,
                  "ReorientableLocalization: needs cl.estimate() -> ParticleCluster<Scalar>");
    static_assert(localization_has_particles<L>::value,
                  "ReorientableLocalization: needs cl.particles() -> const L::Belief&");
    static_assert(localization_has_set_injection_hook<L>::value,
                  "ReorientableLocalization: needs l.set_injection_hook(EvidenceInjectionGate<Scalar>), e.g. "
                  "taking a std::function<std::optional<int>(const Pose2<Scalar>&)>");
    static_assert(localization_has_clear_injection_hook<L>::value,
                  "ReorientableLocalization: needs l.clear_injection_hook()");
    static_assert(localization_has_flip<L>::value, "ReorientableLocalization: needs l.flip(int m)");
    static_assert(localization_has_purge<L>::value, "ReorientableLocalization: needs l.purge()");
    static_assert(localization_has_reset_orientation<L, Rng>::value,
                  "ReorientableLocalization: needs l.reset_orientation(Rng&)");
    static_assert(localization_has_initialize_around<L, Rng>::value,
                  "ReorientableLocalization: needs l.initialize_around(const std::vector<Pose2<Scalar>>&, "
                  "Scalar sigma_xy, Scalar sigma_theta, Rng&)");
  }
  static_assert(std::is_move_constructible<L>::value, "ReorientableLocalization: L must be move constructible");
  return is_reorientable_localization_v<L, Rng>;
}

/// Checks l.step(delta, z, g) for the percepts and generator of a cycle, with a readable compile error.
template <class L, class Percepts, class Rng>
constexpr bool check_localization_step() {
  static_assert(localization_has_step_v<L, Percepts, Rng>,
                "ReorientableLocalization: needs l.step(const Pose2<Scalar>& odometry, const Percepts&, Rng&) "
                "for the percepts and generator passed to ReorientingLocalization::cycle");
  return localization_has_step_v<L, Percepts, Rng>;
}

}  // namespace reorient
