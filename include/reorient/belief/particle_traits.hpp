#pragma once
/// @file
/// ParticleTraits: how reorient reads and writes a caller's own particle type, without copying it.
///
/// A specialisation provides
///   using Scalar = ...;
///   static Pose2<Scalar> pose(const P&);          static void set_pose(P&, const Pose2<Scalar>&);
///   static Scalar weight(const P&);               static void set_weight(P&, Scalar);
/// and, optionally, `static void apply_twin(P&, const SymmetryGroup<Scalar>&, int m)` for hypotheses that
/// carry more than a pose (a Gaussian's covariance must turn with its mean; see gaussian_hypothesis.hpp).
///
/// Three ways to get one:
///  - use reorient::Particle<Scalar> (pose + weight), which has traits already;
///  - a struct with members x, y, heading and weight of one floating type: derive the specialisation from
///    MemberParticleTraits<&P::x, &P::y, &P::rot, &P::weight> (any member names);
///  - write the four functions for anything else (getters, packed storage, ...).
/// The reorientation commands work on any random-access container of such particles.

#include <type_traits>
#include <utility>

#include "reorient/geometry/pose2.hpp"

namespace reorient {

/// The reference particle: a pose hypothesis and its importance weight.
template <class ScalarT>
struct Particle {
  Pose2<ScalarT> pose;
  ScalarT weight{1};
};

using Particled = Particle<double>;
using Particlef = Particle<float>;

template <class P, class Enable = void>
struct ParticleTraits;  // specialise for your particle type

template <class ScalarT>
struct ParticleTraits<Particle<ScalarT>> {
  using Scalar = ScalarT;
  static const Pose2<Scalar>& pose(const Particle<Scalar>& p) { return p.pose; }
  static void set_pose(Particle<Scalar>& p, const Pose2<Scalar>& pose) { p.pose = pose; }
  static Scalar weight(const Particle<Scalar>& p) { return p.weight; }
  static void set_weight(Particle<Scalar>& p, Scalar w) { p.weight = w; }
};

namespace detail {
template <class M>
struct member_pointer;
template <class C, class T>
struct member_pointer<T C::*> {
  using Class = C;
  using Type = T;
};
}  // namespace detail

/// Traits from four data members (x, y, heading in radians, weight) of one floating-point type, e.g.
/// `template <> struct reorient::ParticleTraits<TeamParticle>
///      : reorient::MemberParticleTraits<&TeamParticle::x, &TeamParticle::y, &TeamParticle::rot,
///                                       &TeamParticle::weight> {};`
template <auto X, auto Y, auto Heading, auto Weight>
struct MemberParticleTraits {
  using Class = typename detail::member_pointer<decltype(X)>::Class;
  using Scalar = typename detail::member_pointer<decltype(X)>::Type;
  static_assert(std::is_floating_point<Scalar>::value, "MemberParticleTraits: members must be floating point");
  static_assert(std::is_same<Scalar, typename detail::member_pointer<decltype(Y)>::Type>::value &&
                    std::is_same<Scalar, typename detail::member_pointer<decltype(Heading)>::Type>::value &&
                    std::is_same<Scalar, typename detail::member_pointer<decltype(Weight)>::Type>::value,
                "MemberParticleTraits: x, y, heading and weight must have the same type");

  static Pose2<Scalar> pose(const Class& p) { return Pose2<Scalar>(p.*X, p.*Y, p.*Heading); }
  static void set_pose(Class& p, const Pose2<Scalar>& pose) {
    p.*X = pose.x();
    p.*Y = pose.y();
    p.*Heading = pose.heading();
  }
  static Scalar weight(const Class& p) { return p.*Weight; }
  static void set_weight(Class& p, Scalar w) { p.*Weight = w; }
};

/// The element type of a belief container and its traits.
template <class Belief>
using particle_of = std::decay_t<decltype(*std::begin(std::declval<Belief&>()))>;
template <class Belief>
using traits_of = ParticleTraits<particle_of<Belief>>;
template <class Belief>
using scalar_of = typename traits_of<Belief>::Scalar;

}  // namespace reorient
