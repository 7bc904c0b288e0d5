// A team's own particle storage works with the commands unmodified: a plain struct through
// MemberParticleTraits, and packed Eigen vectors through hand-written traits.
#include <catch2/catch.hpp>

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "reorient/belief/reorientation.hpp"

namespace team {
/// The kind of particle an SPL team's self-locator keeps (B-Human style names).
struct Sample {
  float x, y, rot;
  float weight;
  int cluster_id;  // the team's own bookkeeping, which reorient must not touch
};
}  // namespace team

template <>
struct reorient::ParticleTraits<team::Sample>
    : reorient::MemberParticleTraits<&team::Sample::x, &team::Sample::y, &team::Sample::rot, &team::Sample::weight> {};

/// Packed storage: one Eigen::Vector4f (x, y, heading, weight) per hypothesis.
template <>
struct reorient::ParticleTraits<Eigen::Vector4f> {
  using Scalar = float;
  static Pose2f pose(const Eigen::Vector4f& v) { return Pose2f(v[0], v[1], v[2]); }
  static void set_pose(Eigen::Vector4f& v, const Pose2f& p) { v.head<3>() << p.x(), p.y(), p.heading(); }
  static float weight(const Eigen::Vector4f& v) { return v[3]; }
  static void set_weight(Eigen::Vector4f& v, float w) { v[3] = w; }
};

using namespace reorient;

TEST_CASE("a team's particle struct is flipped and purged in place", "[belief][foreign]") {
  const SymmetryGroupf field(2, Eigen::Vector2f::Zero());
  std::vector<team::Sample> samples{{2.0f, 1.0f, 0.5f, 0.4f, 7}, {2.1f, 0.9f, 0.45f, 0.4f, 7},
                                    {-2.0f, -1.0f, 0.5f - pi_v<float>, 0.2f, 9}};
  const Pose2f estimate(2.05f, 0.95f, 0.48f);
  const Pose2f twin = flip(samples, field, 1, estimate);
  CHECK(samples[0].x == -2.0f);
  CHECK(samples[0].y == -1.0f);
  CHECK(samples[1].x == -2.1f);
  CHECK(samples[2].x == -2.0f);  // the other cluster was not part of the flip
  CHECK(samples[0].cluster_id == 7);
  CHECK(twin.x() == -2.05f);

  // Now every sample stands on the twin of the original estimate: purge keeps them all.
  purge(samples, field, twin);
  REQUIRE(samples.size() == 3);
  CHECK(samples[0].weight == Approx(0.4f));
  CHECK(samples[2].cluster_id == 9);
}

TEST_CASE("packed Eigen storage works through its own traits", "[belief][foreign]") {
  const SymmetryGroupf hall(4, Eigen::Vector2f(1.0f, -1.0f));
  std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> belief{
      Eigen::Vector4f(3.0f, -1.0f, 0.0f, 0.5f), Eigen::Vector4f(1.0f, 1.0f, pi_v<float> / 2, 0.5f)};
  const auto split = split_by_twin(belief, hall, Pose2f(3.0f, -1.0f, 0.0f));
  CHECK(split == std::vector<int>{0, 1});
  purge(belief, split, 1);
  REQUIRE(belief.size() == 1);
  CHECK(belief[0][3] == 1.0f);
  CHECK(belief[0][1] == 1.0f);
}
