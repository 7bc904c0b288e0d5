#pragma once
/// @file
/// The random draws of the percept simulators (spl_percept_simulator.hpp, landmark_percept_simulator.hpp).
///
/// Both draw through std::uniform_real_distribution and std::normal_distribution on the caller's
/// generator, so the same seed gives the same percepts with the same standard library. The helpers have
/// names of their own: an overload set shared with other reorient::detail draws (the view motion's
/// Box–Muller standard_normal for std::mt19937) would make the chosen draw depend on which header a
/// translation unit includes first.

#include <random>

namespace reorient::detail {

/// Keeps a parameter out of template argument deduction (std::type_identity is C++20).
template <class T>
struct NonDeduced {
  using type = T;
};

/// Uniform on [0, 1).
template <class Scalar, class Rng>
Scalar percept_uniform01(Rng& rng) {
  return std::uniform_real_distribution<Scalar>(Scalar(0), Scalar(1))(rng);
}

/// Standard normal.
template <class Scalar, class Rng>
Scalar percept_normal(Rng& rng) {
  return std::normal_distribution<Scalar>(Scalar(0), Scalar(1))(rng);
}

}  // namespace reorient::detail
