// Wiring reorient's reorientation commands into a filter you already have, without changing its particle
// type: declare ParticleTraits for it (here from its members) and call the free functions.
//
//   build/bin/reorient_example_own_filter
#include <cstdio>
#include <random>
#include <vector>

#include <reorient/belief/reorientation.hpp>

namespace my_team {
struct Sample {  // the existing particle type, untouched
  float x, y, rot, weight;
};
}  // namespace my_team

template <>
struct reorient::ParticleTraits<my_team::Sample>
    : reorient::MemberParticleTraits<&my_team::Sample::x, &my_team::Sample::y, &my_team::Sample::rot,
                                     &my_team::Sample::weight> {};

int main() {
  using namespace reorient;
  // The field's symmetry: normally from `reorient analyze field.geojson --json` (rotation_order, center).
  const SymmetryGroupf field(2, Eigen::Vector2f::Zero());

  // A belief that settled on the wrong half, plus a few samples on the right one.
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  std::vector<my_team::Sample> samples;
  for (int i = 0; i < 90; ++i) samples.push_back({2.0f + noise(rng), 1.0f + noise(rng), 0.5f + noise(rng), 1.0f / 100});
  for (int i = 0; i < 10; ++i) samples.push_back({-2.0f + noise(rng), -1.0f + noise(rng), 0.5f - pi_v<float>, 1.0f / 100});
  const Pose2f estimate(2.0f, 1.0f, 0.5f);

  const auto split = split_by_twin(samples, field, estimate);
  const auto mass = twin_weights(samples, split, field.order());
  std::printf("belief on the estimate's side: %.2f, on its twin: %.2f\n", mass[0], mass[1]);

  // A symmetry-breaking feature says "you are at your twin": flip, keeping the local shape of the cluster.
  const Pose2f corrected = flip(samples, field, 1, estimate);
  std::printf("flipped estimate: (%.2f, %.2f, %.2f)\n", corrected.x(), corrected.y(), corrected.heading());

  // Sure now: drop whatever sits on other twins.
  purge(samples, field, corrected);
  std::printf("after purge: %zu samples, all on (%.1f, %.1f)'s side\n", samples.size(), corrected.x(), corrected.y());
  return 0;
}
