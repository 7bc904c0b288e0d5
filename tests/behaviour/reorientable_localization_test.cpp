// The ReorientableLocalization requirements of ReorientingLocalization<Mcl>: the reference
// MonteCarloLocalization meets them (float and double), and a localization lacking any one expression is
// detected by that expression's trait and by the aggregate.
#include <catch2/catch.hpp>

#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "reorient/behaviour/reorientable_localization.hpp"
#include "reorient/belief/mcl/landmark_percepts.hpp"
#include "reorient/belief/mcl/landmark_sensor_model.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/odometry_motion_model.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/belief/particle_traits.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

using namespace reorient;

namespace {

template <class S>
using SplMcl = MonteCarloLocalization<S, OdometryMotionModel<S>, SplSensorModel<S>>;
using ArenaMcl = MonteCarloLocalization<double, OdometryMotionModel<double>, LandmarkSensorModel<double>>;

static_assert(check_reorientable_localization<SplMcl<double>>());
static_assert(check_reorientable_localization<SplMcl<float>>());
static_assert(check_reorientable_localization<ArenaMcl>());
static_assert(check_localization_step<SplMcl<double>, SplPercepts<double>, std::mt19937>());
static_assert(check_localization_step<ArenaMcl, LandmarkPercepts<double>, std::mt19937>());

// One expression each (declarations suffice: the traits look at expressions, never call them), composed
// into localizations that lack exactly one.
struct BeliefPart {
  using Belief = std::vector<Particled>;
};
struct SymmetryGroupPart {
  const SymmetryGroupd& symmetry_group() const;
};
struct EstimatePart {
  ParticleCluster<double> estimate() const;
};
struct ParticlesPart {
  const std::vector<Particled>& particles() const;
};
struct StepPart {
  template <class Percepts, class Rng>
  void step(const Pose2d& delta, const Percepts& z, Rng& rng);
};
struct SetHookPart {
  void set_injection_hook(std::function<std::optional<int>(const Pose2d&)> hook);
};
struct ClearHookPart {
  void clear_injection_hook();
};
struct FlipPart {
  Pose2d flip(int m);
};
struct PurgePart {
  void purge();
};
struct ResetOrientationPart {
  template <class Rng>
  void reset_orientation(Rng& rng);
};
struct InitializeAroundPart {
  template <class Rng>
  void initialize_around(const std::vector<Pose2d>& poses, double sigma_xy, double sigma_theta, Rng& rng);
};

template <class... Parts>
struct Localization : Parts... {};

using Complete = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart, SetHookPart,
                              ClearHookPart, FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoBelief = Localization<SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart, SetHookPart, ClearHookPart,
                              FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoSymmetryGroup = Localization<BeliefPart, EstimatePart, ParticlesPart, StepPart, SetHookPart, ClearHookPart,
                                     FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoEstimate = Localization<BeliefPart, SymmetryGroupPart, ParticlesPart, StepPart, SetHookPart, ClearHookPart,
                                FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoParticles = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, StepPart, SetHookPart, ClearHookPart,
                                 FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoStep = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, SetHookPart, ClearHookPart,
                            FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoSetHook = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart, ClearHookPart,
                               FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoClearHook = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart, SetHookPart,
                                 FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoFlip = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart, SetHookPart,
                            ClearHookPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;
using NoPurge = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart, SetHookPart,
                             ClearHookPart, FlipPart, ResetOrientationPart, InitializeAroundPart>;
using NoResetOrientation = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart,
                                        SetHookPart, ClearHookPart, FlipPart, PurgePart, InitializeAroundPart>;
using NoInitializeAround = Localization<BeliefPart, SymmetryGroupPart, EstimatePart, ParticlesPart, StepPart,
                                        SetHookPart, ClearHookPart, FlipPart, PurgePart, ResetOrientationPart>;

/// A member of the wrong shape: the estimate is a bare pose, not a ParticleCluster.
struct PoseEstimatePart {
  Pose2d estimate() const;
};
using PoseEstimate = Localization<BeliefPart, SymmetryGroupPart, PoseEstimatePart, ParticlesPart, StepPart, SetHookPart,
                                  ClearHookPart, FlipPart, PurgePart, ResetOrientationPart, InitializeAroundPart>;

/// Not movable: ReorientingLocalization owns its localization.
struct Pinned : Complete {
  Pinned() = default;
  Pinned(Pinned&&) = delete;
};

static_assert(check_reorientable_localization<Complete>());
static_assert(localization_has_step_v<Complete, SplPercepts<double>, std::mt19937>);

}  // namespace

TEST_CASE("ReorientableLocalization: the reference MonteCarloLocalization meets every requirement",
          "[behaviour][requirements]") {
  CHECK(is_reorientable_localization_v<SplMcl<double>>);
  CHECK(is_reorientable_localization_v<SplMcl<float>>);
  CHECK(is_reorientable_localization_v<ArenaMcl>);
  CHECK(localization_has_step_v<SplMcl<double>, SplPercepts<double>, std::mt19937>);
  CHECK(localization_has_step_v<SplMcl<float>, SplPercepts<float>, std::mt19937>);
  CHECK(localization_has_step_v<ArenaMcl, LandmarkPercepts<double>, std::mt19937>);
  CHECK(localization_has_belief<SplMcl<float>>::value);
  CHECK(localization_has_symmetry_group<SplMcl<double>>::value);
  CHECK(localization_has_estimate<SplMcl<double>>::value);
  CHECK(localization_has_particles<SplMcl<double>>::value);
  CHECK(localization_has_set_injection_hook<SplMcl<double>>::value);
  CHECK(localization_has_clear_injection_hook<SplMcl<double>>::value);
  CHECK(localization_has_flip<SplMcl<double>>::value);
  CHECK(localization_has_purge<SplMcl<double>>::value);
  CHECK(localization_has_reset_orientation<SplMcl<double>, std::mt19937>::value);
  CHECK(localization_has_initialize_around<SplMcl<double>, std::mt19937>::value);
}

TEST_CASE("ReorientableLocalization: a localization lacking one expression is detected", "[behaviour][requirements]") {
  CHECK(is_reorientable_localization_v<Complete>);

  CHECK_FALSE(localization_has_belief<NoBelief>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoBelief>);
  CHECK_FALSE(localization_has_symmetry_group<NoSymmetryGroup>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoSymmetryGroup>);
  CHECK_FALSE(localization_has_estimate<NoEstimate>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoEstimate>);
  CHECK_FALSE(localization_has_estimate<PoseEstimate>::value);
  CHECK_FALSE(is_reorientable_localization_v<PoseEstimate>);
  CHECK_FALSE(localization_has_particles<NoParticles>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoParticles>);
  CHECK_FALSE(localization_has_set_injection_hook<NoSetHook>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoSetHook>);
  CHECK_FALSE(localization_has_clear_injection_hook<NoClearHook>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoClearHook>);
  CHECK_FALSE(localization_has_flip<NoFlip>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoFlip>);
  CHECK_FALSE(localization_has_purge<NoPurge>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoPurge>);
  CHECK_FALSE(localization_has_reset_orientation<NoResetOrientation, std::mt19937>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoResetOrientation>);
  CHECK_FALSE(localization_has_initialize_around<NoInitializeAround, std::mt19937>::value);
  CHECK_FALSE(is_reorientable_localization_v<NoInitializeAround>);
  CHECK_FALSE(is_reorientable_localization_v<Pinned>);

  // step is checked per percept type (by cycle()), so the aggregate does not see it.
  CHECK_FALSE(localization_has_step_v<NoStep, SplPercepts<double>, std::mt19937>);
  CHECK(is_reorientable_localization_v<NoStep>);

  // Every other requirement stays detected when one is missing.
  CHECK(localization_has_flip<NoPurge>::value);
  CHECK(localization_has_purge<NoFlip>::value);
}
