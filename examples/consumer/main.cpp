// A robot program built against an installed reorient core, as a team's own project would be: its own
// particle type, the reorientation commands on it, and every result checked against numbers computed
// here without the library (g_m·P = rotation by 2πm/n about the centre c, thesis eq. 3.14). Exits with
// status 1 and one line per wrong result on stderr; with 0 and one line on stdout when all are right.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <reorient/belief/reorientation.hpp>

namespace team {
/// The team's particle, untouched: extra members ride along through every command.
struct Hypothesis {
  int id;
  double px, py, theta;
  double likelihood;
  std::uint8_t flags;
};
}  // namespace team

template <>
struct reorient::ParticleTraits<team::Hypothesis>
    : reorient::MemberParticleTraits<&team::Hypothesis::px, &team::Hypothesis::py, &team::Hypothesis::theta,
                                     &team::Hypothesis::likelihood> {};

namespace {

constexpr double kTolerance = 1e-9;   // poses: metres and radians
constexpr double kWeightTolerance = 1e-12;
constexpr double kPi = 3.14159265358979323846;

int failures = 0;

/// Reports one wrong result; after the tenth only counts them.
void fail(const std::string& what) {
  if (++failures <= 10) std::fprintf(stderr, "reorient_consumer: %s\n", what.c_str());
}

struct Expected {
  double x, y, theta;
};

/// g_m·P for the n-fold rotation group about (cx, cy), written out: the reference the library must match.
Expected twin_of(double x, double y, double theta, int n, double cx, double cy, int m) {
  const double a = 2 * kPi * m / n, c = std::cos(a), s = std::sin(a);
  return {cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy), theta + a};
}

bool at(const team::Hypothesis& h, const Expected& e) {
  return std::hypot(h.px - e.x, h.py - e.y) <= kTolerance &&
         std::abs(std::remainder(h.theta - e.theta, 2 * kPi)) <= kTolerance;
}

std::string describe(const team::Hypothesis& h) {
  return "hypothesis " + std::to_string(h.id) + " at (" + std::to_string(h.px) + ", " + std::to_string(h.py) +
         ", " + std::to_string(h.theta) + ")";
}

/// Runs every check; returns the process' exit status.
int run() {
  // A square hall: 4-fold about a centre off the origin.
  constexpr int n = 4;
  constexpr double cx = 0.5, cy = -0.25;
  const reorient::SymmetryGroupd hall(n, Eigen::Vector2d(cx, cy));
  const reorient::Pose2d estimate(3.0, 1.0, 0.4);

  // 60 hypotheses around the estimate, 30 around its twin m = 2, 10 around its twin m = 3, none at m = 1.
  std::vector<team::Hypothesis> belief;
  std::vector<int> expected_split;
  for (int i = 0; i < 100; ++i) {
    const int m = i < 60 ? 0 : i < 90 ? 2 : 3;
    const Expected center = twin_of(estimate.x(), estimate.y(), estimate.heading(), n, cx, cy, m);
    belief.push_back({i, center.x + 0.15 * std::sin(1.7 * i), center.y + 0.15 * std::cos(2.3 * i),
                      center.theta + 0.1 * std::sin(0.9 * i), 1.0 + i % 4, static_cast<std::uint8_t>(i % 3)});
    expected_split.push_back(m);
  }
  reorient::normalize_weights(belief);
  double raw_total = 0;
  for (int i = 0; i < 100; ++i) raw_total += 1.0 + i % 4;
  std::vector<double> expected_mass(n, 0.0);
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const double w = (1.0 + static_cast<int>(i) % 4) / raw_total;
    if (std::abs(belief[i].likelihood - w) > kWeightTolerance)
      fail("normalize_weights: hypothesis " + std::to_string(i) + " has weight " + std::to_string(belief[i].likelihood) +
           ", expected " + std::to_string(w));
    expected_mass[static_cast<std::size_t>(expected_split[i])] += w;
  }

  // Which twin of the estimate each hypothesis sits on, and the mass on each twin.
  const std::vector<int> split = reorient::split_by_twin(belief, hall, estimate);
  if (split != expected_split) fail("split_by_twin: clusters differ from the twins the belief was built on");
  const std::vector<double> mass = reorient::twin_weights(belief, split, n);
  for (int m = 0; m < n; ++m)
    if (std::abs(mass[static_cast<std::size_t>(m)] - expected_mass[static_cast<std::size_t>(m)]) > kWeightTolerance)
      fail("twin_weights: twin " + std::to_string(m) + " holds " + std::to_string(mass[static_cast<std::size_t>(m)]) +
           ", expected " + std::to_string(expected_mass[static_cast<std::size_t>(m)]));

  // flip(1): the estimate's cluster moves by g_1, every other hypothesis and every weight stays bit for bit.
  const std::vector<team::Hypothesis> before = belief;
  const int m = 1;
  const reorient::Pose2d corrected = reorient::flip(belief, hall, m, estimate);
  const Expected corrected_expected = twin_of(estimate.x(), estimate.y(), estimate.heading(), n, cx, cy, 1);
  if (!at({-1, corrected.x(), corrected.y(), corrected.heading(), 0, 0}, corrected_expected))
    fail("flip: returned estimate (" + std::to_string(corrected.x()) + ", " + std::to_string(corrected.y()) + ", " +
         std::to_string(corrected.heading()) + ") is not g_1 of the estimate");
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const team::Hypothesis& h = belief[i];
    const team::Hypothesis& old = before[i];
    if (h.id != old.id || h.flags != old.flags || h.likelihood != old.likelihood)
      fail("flip: " + describe(h) + " changed its id, flags or weight");
    if (expected_split[i] == 0) {
      if (!at(h, twin_of(old.px, old.py, old.theta, n, cx, cy, 1)))
        fail("flip: " + describe(h) + " is not at g_1 of its pose before the flip");
    } else if (h.px != old.px || h.py != old.py || h.theta != old.theta) {
      fail("flip: " + describe(h) + " is outside the estimate's cluster but moved");
    }
  }

  // flip(1) then flip(n − 1) is the identity.
  std::vector<team::Hypothesis> round_trip = belief;
  reorient::flip(round_trip, hall, n - m, corrected);
  for (std::size_t i = 0; i < round_trip.size(); ++i)
    if (!at(round_trip[i], {before[i].px, before[i].py, before[i].theta}))
      fail("flip(1) then flip(3): " + describe(round_trip[i]) + " is not back where it started");

  // purge: only the flipped cluster stays, in order, untouched, with weights renormalised over it.
  const std::vector<team::Hypothesis> flipped = belief;
  reorient::purge(belief, hall, corrected);
  if (belief.size() != 60) fail("purge: kept " + std::to_string(belief.size()) + " hypotheses, expected 60");
  double kept_total = 0;
  for (int i = 0; i < 60; ++i) kept_total += flipped[static_cast<std::size_t>(i)].likelihood;
  double sum = 0;
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const team::Hypothesis& h = belief[i];
    const team::Hypothesis& old = flipped[i];
    sum += h.likelihood;
    if (h.id != static_cast<int>(i) || h.flags != old.flags || h.px != old.px || h.py != old.py || h.theta != old.theta)
      fail("purge: position " + std::to_string(i) + " holds " + describe(h) + ", expected hypothesis " +
           std::to_string(i) + " as flipped");
    else if (std::abs(h.likelihood - old.likelihood / kept_total) > kWeightTolerance)
      fail("purge: " + describe(h) + " has weight " + std::to_string(h.likelihood) + ", expected " +
           std::to_string(old.likelihood / kept_total));
  }
  if (std::abs(sum - 1.0) > kWeightTolerance) fail("purge: weights sum to " + std::to_string(sum) + ", expected 1");

  // Purging to emptiness is refused with reorient::InvalidArgument, and the belief is left as it was.
  const std::vector<team::Hypothesis> purged = belief;
  try {
    reorient::purge(belief, hall, corrected, reorient::PoseMetricd{}, 2);
    fail("purge of the empty twin 2: no exception");
  } catch (const reorient::InvalidArgument&) {
    if (belief.size() != purged.size()) fail("purge of the empty twin 2: the belief changed before the exception");
  }

  if (failures > 0) {
    std::fprintf(stderr, "reorient_consumer: %d check(s) failed\n", failures);
    return 1;
  }
  std::printf("reorient_consumer: split, flip, flip back and purge of %zu hypotheses on a %d-fold hall: all right\n",
              before.size(), n);
  return 0;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const reorient::Error& e) {
    std::fprintf(stderr, "reorient_consumer: unexpected reorient::Error: %s\n", e.what());
    return 1;
  }
}
