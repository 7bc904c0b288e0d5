// View-direction filter (thesis §3.5, §4.2): histogram distances, patch search with column wrap, ray–wall
// intersection and the motion models, the ideal measurement, the filter loop and the §4.2.1 error helpers.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/evaluation.hpp"
#include "reorient/features/room_awareness/view_filter.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "room_awareness/allocation_counter.hpp"
#include "room_awareness/synthetic_room.hpp"
#include "support/generators.hpp"

using namespace reorient;
using Catch::Contains;

namespace {

template <class Scalar>
ColourHistogram<Scalar> histogram_of(std::initializer_list<std::pair<int, double>> bins) {
  ColourHistogram<Scalar> h = ColourHistogram<Scalar>::Zero();
  for (const auto& [b, v] : bins) h[b] = Scalar(v);
  return h;
}

template <class Scalar>
Scalar tol() {
  return std::is_same<Scalar, float>::value ? Scalar(2e-4) : Scalar(1e-9);
}

template <class Scalar>
ViewMotionParams<Scalar> noiseless(ViewMotionModel model) {
  ViewMotionParams<Scalar> p;
  p.model = model;
  p.alpha = p.alpha_per_radian = p.alpha_per_metre = 0;
  return p;
}

template <class Scalar>
CameraView<Scalar> view_at(Scalar x, Scalar y, Scalar z, Scalar yaw, Scalar elevation) {
  CameraView<Scalar> v;
  v.center << x, y, z;
  v.yaw = yaw;
  v.elevation = elevation;
  return v;
}

}  // namespace

TEMPLATE_TEST_CASE("SSD and chi-squared match hand-computed values", "[filter][distances]", float, double) {
  using Scalar = TestType;
  const auto m = histogram_of<Scalar>({{0, 0.25}, {1, 0.75}});
  const auto h = histogram_of<Scalar>({{0, 0.5}, {1, 0.5}});
  // Eq. 3.21: 0.25² + 0.25² = 0.125. Eq. 3.22: ½ (0.0625/0.75 + 0.0625/1.25) = 1/15; empty bins skipped.
  CHECK(ssd_distance(m, h) == Approx(0.125).epsilon(1e-6));
  CHECK(chi2_distance(m, h) == Approx(1.0 / 15.0).epsilon(1e-6));
  const auto a = histogram_of<Scalar>({{2, 1.0}}), b = histogram_of<Scalar>({{3, 1.0}});
  CHECK(ssd_distance(a, b) == Approx(2.0));
  CHECK(chi2_distance(a, b) == Approx(1.0));
  CHECK(ssd_distance(m, m) == 0);
  CHECK(chi2_distance(m, m) == 0);
  CHECK(histogram_distance(HistogramNorm::chi2, m, h) == chi2_distance(m, h));
}

TEMPLATE_TEST_CASE("Per-tile distances are averaged with the documented unseen handling", "[filter][distances]", float,
                   double) {
  using Scalar = TestType;
  CylinderParams<Scalar> cp;
  cp.rows = 1;
  cp.columns = 4;
  const Cylinder<Scalar> cyl(cp);
  BackgroundModel<Scalar> model(4, 5);
  const auto ha = histogram_of<Scalar>({{0, 1.0}}), hb = histogram_of<Scalar>({{1, 1.0}});
  const auto hb2 = histogram_of<Scalar>({{1, 0.5}, {2, 0.5}});
  model.update(0, ha);
  model.update(1, hb);  // tiles 2, 3 unseen
  const PerceivedTiles<Scalar> seen{{0, ha}, {1, hb2}};
  const Scalar f_b_b2 = ssd_distance(hb, hb2), f_b_a = ssd_distance(hb, ha), f_a_b2 = ssd_distance(ha, hb2);
  ViewDistanceParams<Scalar> penalty;  // defaults: ssd, penalty 0.25
  std::vector<Scalar> d;
  view_distances(cyl, model, seen, 0, penalty, d);
  REQUIRE(d.size() == 4);
  CHECK(d[0] == Approx((0 + f_b_b2) / 2));
  CHECK(d[1] == Approx((f_b_a + Scalar(0.25)) / 2));   // tile 1 → model 2 is unseen
  CHECK(d[2] == Approx(0.25));                         // both unseen
  CHECK(d[3] == Approx((Scalar(0.25) + f_a_b2) / 2));  // 0 → 3 unseen, 1 → 0 (wraps)
  ViewDistanceParams<Scalar> skip;
  skip.unseen = UnseenTiles::skip;
  view_distances(cyl, model, seen, 0, skip, d);
  CHECK(d[1] == Approx(f_b_a));
  CHECK(d[2] == Approx(0.25));  // nothing contributes: the penalty value
  CHECK(d[3] == Approx(f_a_b2));
  CHECK(view_distance_at(cyl, model, seen, 0, 3, skip) == d[3]);
}

TEMPLATE_TEST_CASE("A unique patch gives the distance minimum at its tile also across the column wrap",
                   "[filter][distances]", float, double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};  // 2 × 26
  std::mt19937 rng(7);
  const auto flat = reorient::testing::random_histogram<Scalar>(rng);
  for (int c : {12, 25, 0}) {
    INFO("unique patch centred on column " << c);
    BackgroundModel<Scalar> unique(cyl.tiles(), 5);
    for (int t = 0; t < cyl.tiles(); ++t) unique.update(t, reorient::testing::random_histogram<Scalar>(rng));
    auto in_patch = [&](int t) {
      return std::abs(angle_diff(cyl.column_angle(cyl.column_of(t)), cyl.column_angle(c))) <
             Scalar(1.5) * cyl.column_width();
    };
    BackgroundModel<Scalar> model(cyl.tiles(), 5);
    for (int t = 0; t < cyl.tiles(); ++t) model.update(t, in_patch(t) ? unique.mean(t) : flat);
    // Perceived: the patch's histograms labelled around view centre column 10.
    PerceivedTiles<Scalar> seen;
    for (int r = 0; r < 2; ++r)
      for (int dc = -1; dc <= 1; ++dc) seen.emplace_back(cyl.tile(r, 10 + dc), unique.mean(cyl.tile(r, c + dc)));
    for (ViewDistanceKind kind : {ViewDistanceKind::ssd, ViewDistanceKind::chi2, ViewDistanceKind::patch}) {
      ViewDistanceParams<Scalar> p;
      p.kind = kind;
      std::vector<Scalar> d;
      view_distances(cyl, model, seen, cyl.tile(0, 10), p, d);
      const int best = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
      CHECK(cyl.column_of(best) == c);
      CHECK(cyl.row_of(best) == 0);
      CHECK(d[static_cast<std::size_t>(best)] <= Scalar(1e-6));
    }
    // 2-D patch search: perceived row 0 only, but its content is the model's row 1 → best tile in row 1.
    PerceivedTiles<Scalar> low;
    for (int dc = -1; dc <= 1; ++dc) low.emplace_back(cyl.tile(0, 10 + dc), unique.mean(cyl.tile(1, c + dc)));
    ViewDistanceParams<Scalar> p;
    p.kind = ViewDistanceKind::patch;
    p.patch_norm = HistogramNorm::chi2;
    std::vector<Scalar> d;
    view_distances(cyl, model, low, cyl.tile(0, 10), p, d);
    const int best = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
    CHECK(best == cyl.tile(1, c));
  }
}

TEMPLATE_TEST_CASE("The ray meets the wall where a hand-solved case says with the camera off-centre",
                   "[filter][geometry]", float, double) {
  using Scalar = TestType;
  using V2 = Eigen::Matrix<Scalar, 2, 1>;
  CylinderParams<Scalar> cp;
  cp.radius = 2;
  const Cylinder<Scalar> cyl(cp);
  const Scalar pi = pi_v<Scalar>;
  // From (1, 0): |(1 + t cos ψ, t sin ψ)| = 2.
  CHECK(*intersect_wall(cyl, V2(1, 0), pi / 2) == Approx(std::sqrt(3.0)).epsilon(1e-5));  // t² = 3
  CHECK(*intersect_wall(cyl, V2(1, 0), Scalar(0)) == Approx(1.0).epsilon(1e-5));          // ahead: 2 − 1
  CHECK(*intersect_wall(cyl, V2(1, 0), -pi) == Approx(3.0).epsilon(1e-5));                // behind: 2 + 1
  // ψ = π/4: t² + √2 t − 3 = 0 → t = (√14 − √2)/2.
  CHECK(*intersect_wall(cyl, V2(1, 0), pi / 4) == Approx((std::sqrt(14.0) - std::sqrt(2.0)) / 2).epsilon(1e-5));
  const auto hit = wall_point_of_ray(cyl, Eigen::Matrix<Scalar, 3, 1>(1, 0, 1), pi / 2, pi / 4);
  REQUIRE(hit);
  CHECK(hit->theta == Approx(pi / 3).epsilon(1e-5));
  CHECK(hit->z == Approx(1 + std::sqrt(3.0)).epsilon(1e-5));  // tan(π/4) · √3 above the camera
  // The centre need not be the origin.
  cp.center = V2(Scalar(0.5), Scalar(-0.5));
  const Cylinder<Scalar> shifted(cp);
  CHECK(*intersect_wall(shifted, V2(Scalar(1.5), Scalar(-0.5)), pi / 2) == Approx(std::sqrt(3.0)).epsilon(1e-5));
  // No intersection from outside or on the wall.
  CHECK_FALSE(intersect_wall(cyl, V2(3, 0), pi));
  CHECK_FALSE(intersect_wall(cyl, V2(2, 0), pi));
}

TEST_CASE("The ray-wall intersection solves the wall equation with a positive range", "[filter][geometry][property]") {
  rc::prop("|q + t d| = r and t > 0 for every camera inside and every heading", [] {
    CylinderParams<double> cp;
    cp.radius = *testing::scalar_in<double>(0.5, 10);
    cp.center = Eigen::Vector2d(*testing::scalar_in<double>(-5, 5), *testing::scalar_in<double>(-5, 5));
    const Cylinderd cyl(cp);
    const double rho = *testing::scalar_in<double>(0, 0.999) * cp.radius, phi = *testing::scalar_in<double>(-4, 4);
    const Eigen::Vector2d origin = cp.center + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const double heading = *testing::scalar_in<double>(-4, 4);
    const auto t = intersect_wall(cyl, origin, heading);
    RC_ASSERT(t.has_value());
    RC_ASSERT(*t > 0);
    const Eigen::Vector2d p = origin + *t * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    RC_ASSERT(std::abs((p - cp.center).norm() - cp.radius) <= 1e-9 * (1 + cp.radius));
  });
}

TEMPLATE_TEST_CASE("F^R keeps a particle on the true view point under pure head motion", "[filter][motion]", float,
                   double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};
  // Off-centre camera; the head turns and tilts, the centre stays.
  CameraView<Scalar> before = view_at<Scalar>(Scalar(1.5), Scalar(-1.0), Scalar(0.5), Scalar(0.3), Scalar(0.05));
  const auto start = expected_view_point(cyl, before);
  REQUIRE(start);
  ViewParticle<Scalar> p = place_view_particle(cyl, start->theta, start->z);
  ViewMotion<Scalar> motion(cyl, noiseless<Scalar>(ViewMotionModel::about_camera));
  std::mt19937 rng(1);
  for (int step = 1; step <= 12; ++step) {
    CameraView<Scalar> after = before;
    after.yaw = wrap_angle(before.yaw + Scalar(0.4));
    after.elevation = Scalar(0.05) + Scalar(0.05) * std::sin(Scalar(step));
    std::vector<ViewParticle<Scalar>> ps{p};
    motion.apply(ps, CameraMotion<Scalar>{before, after}, rng);
    p = ps[0];
    const auto truth = expected_view_point(cyl, after);
    REQUIRE(truth);
    CHECK(std::abs(angle_diff(p.theta, truth->theta)) <= tol<Scalar>() * 10);
    CHECK(p.z == Approx(truth->z).margin(tol<Scalar>() * 10));
    CHECK(p.tile == cyl.tile_at(truth->theta, truth->z));
    before = after;
  }
}

TEMPLATE_TEST_CASE("F^R takes the ray from the old camera centre and intersects from the new one", "[filter][motion]",
                   float, double) {
  using Scalar = TestType;
  CylinderParams<Scalar> cp;
  cp.radius = 2;
  cp.z_min = 0;
  cp.z_max = 2;
  const Cylinder<Scalar> cyl(cp);
  const Scalar pi = pi_v<Scalar>;
  // Looking along +y at (0, 2) from the centre; the camera then steps to (1, 0) without turning: the
  // same heading now meets the wall at (1, √3), θ = π/3.
  const auto p = place_view_particle(cyl, pi / 2, Scalar(1));
  const CameraMotion<Scalar> step{view_at<Scalar>(0, 0, 1, pi / 2, 0), view_at<Scalar>(1, 0, 1, pi / 2, 0)};
  const auto moved = rotate_about_camera(cyl, p, step, Scalar(0), Scalar(0));
  CHECK(moved.theta == Approx(pi / 3).epsilon(1e-5));
  CHECK(moved.z == Approx(1).epsilon(1e-5));
  // F^W turns about the centre by the yaw change only.
  const CameraMotion<Scalar> turn{view_at<Scalar>(1, 0, 1, 0, 0), view_at<Scalar>(1, 0, 1, Scalar(0.5), 0)};
  CHECK(rotate_about_center(cyl, p, turn, Scalar(0), Scalar(0)).theta == Approx(pi / 2 + Scalar(0.5)).epsilon(1e-5));
  // F^S ignores the motion.
  CHECK(static_noise(cyl, p, Scalar(0), Scalar(0)).theta == Approx(pi / 2).epsilon(1e-6));
  // A camera outside the cylinder falls back to F^W.
  const CameraMotion<Scalar> outside{view_at<Scalar>(3, 0, 1, 0, 0), view_at<Scalar>(3, 0, 1, Scalar(0.5), 0)};
  CHECK(rotate_about_camera(cyl, p, outside, Scalar(0), Scalar(0)).theta == Approx(pi / 2 + Scalar(0.5)).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("Motion noise is the floor plus terms proportional to the motion", "[filter][motion]", float,
                   double) {
  using Scalar = TestType;
  ViewMotionParams<Scalar> p;  // 0.02 + 0.05/rad + 0.05/m
  const CameraMotion<Scalar> m{view_at<Scalar>(0, 0, Scalar(0.5), 0, 0),
                               view_at<Scalar>(Scalar(0.3), Scalar(0.4), Scalar(0.5), Scalar(-0.2), Scalar(0.1))};
  const auto s = view_motion_noise(p, m);
  CHECK(s.horizontal == Approx(0.02 + 0.05 * 0.2 + 0.05 * 0.5).epsilon(1e-5));
  CHECK(s.vertical == Approx(0.02 + 0.05 * 0.1 + 0.05 * 0.5).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("F^S only spreads the particles: the mean stays and the spread follows alpha", "[filter][motion]",
                   float, double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};
  for (Scalar alpha : {Scalar(0.02), Scalar(0.1)}) {
    ViewMotionParams<Scalar> p;
    p.model = ViewMotionModel::static_noise;
    p.alpha = alpha;
    ViewMotion<Scalar> motion(cyl, p);
    std::vector<ViewParticle<Scalar>> ps(4000, place_view_particle(cyl, Scalar(3.1), Scalar(1)));  // near the cut
    std::mt19937 rng(3);
    motion.apply(ps, CameraMotion<Scalar>::stationary(view_at<Scalar>(0, 0, 1, 0, 0)), rng);
    const auto mean = mean_view_point(cyl, ps);
    REQUIRE(mean.defined);
    CHECK(std::abs(angle_diff(mean.theta, Scalar(3.1))) <= 4 * alpha / std::sqrt(Scalar(4000)));
    CHECK(std::sqrt(angular_variance(ps, mean.theta)) == Approx(alpha).epsilon(0.05));
  }
}

TEMPLATE_TEST_CASE("The ideal measurement is minimal at the true view point and sums to one", "[filter][ideal]", float,
                   double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};
  const WallPoint<Scalar> truth{Scalar(-2.0), Scalar(1.3)};
  std::vector<Scalar> d;
  ideal_distances(cyl, truth, Scalar(1), d);
  REQUIRE(d.size() == 52);
  Scalar sum(0);
  for (Scalar v : d) sum += v;
  CHECK(sum == Approx(1).epsilon(1e-5));
  const int best = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
  CHECK(best == cyl.tile_at(truth.theta, truth.z));
  // Eq. 4.6 along the wall: a quarter turn on the 4 m wall at equal height is 2π m.
  CHECK(wall_distance(cyl, WallPoint<Scalar>{0, 1}, WallPoint<Scalar>{pi_v<Scalar> / 2, 1}) ==
        Approx(2 * pi_v<double>).epsilon(1e-5));
  CHECK_THROWS_WITH(ideal_distances(cyl, truth, Scalar(0.3), d), Contains("sigma"));
}

TEMPLATE_TEST_CASE("With the ideal measurement the thesis configuration tracks a head sweep", "[filter][ideal]", float,
                   double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};
  ViewFilterParams<Scalar> fp;     // §4.3: 100 particles, F^R, α = 0.02, resample 0.02, injection on
  fp.temperature = Scalar(0.002);  // the ideal table's values differ by ~pdf(0)/tiles
  const Pose2<Scalar> robot(Scalar(1.2), Scalar(-0.8), Scalar(0.4));
  auto camera = [&](int k) { return camera_view(robot, Scalar(1.5) * std::sin(Scalar(k) * Scalar(0.1)), Scalar(0)); };
  fp.initialization = ViewInitialization::given;
  const auto start = expected_view_point(cyl, camera(0));
  REQUIRE(start);
  fp.initial_theta = start->theta;
  fp.initial_z = start->z;
  ViewDirectionFilter<Scalar> filter(cyl, fp);
  std::mt19937 rng(11);
  ErrorSeries<Scalar> errors;
  std::vector<Scalar> d;
  for (int k = 1; k <= 200; ++k) {
    const CameraMotion<Scalar> motion{camera(k - 1), camera(k)};
    const auto truth = expected_view_point(cyl, motion.current);
    ideal_distances(cyl, WallPoint<Scalar>{truth->theta, clamp_to_band(cyl, truth->z)}, Scalar(1), d);
    filter.update(motion, d, rng);
    const auto e = filter.estimate();
    REQUIRE(e.defined);
    errors.add(view_angle_error(truth->theta, e.theta));
  }
  CHECK(errors.mean() < cyl.column_width() / 2);
  CHECK(errors.max() < cyl.column_width() * 2);
}

TEMPLATE_TEST_CASE("A trained model gives the view direction from a uniform start within a few cycles",
                   "[filter][closed_loop]", float, double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};
  std::mt19937 world(5);
  const auto room = reorient::testing::random_room(cyl, world);
  const Pose2<Scalar> robot(Scalar(1.0), Scalar(-0.5), Scalar(2.0));
  auto camera = [&](int k) { return camera_view(robot, Scalar(1.4) * std::sin(Scalar(k) * Scalar(0.15)), Scalar(0)); };
  for (ViewDistanceKind kind : {ViewDistanceKind::ssd, ViewDistanceKind::chi2, ViewDistanceKind::patch}) {
    INFO("distance kind " << static_cast<int>(kind));
    ViewFilterParams<Scalar> fp;
    fp.distance.kind = kind;
    ViewDirectionFilter<Scalar> filter(cyl, fp);  // uniform start
    std::mt19937 rng(17), noise(23);
    for (int k = 1; k <= 120; ++k) {
      const CameraMotion<Scalar> motion{camera(k - 1), camera(k)};
      const auto truth = expected_view_point(cyl, motion.current);
      const int column = cyl.column_at(truth->theta);
      const auto seen = reorient::testing::perceive_columns(cyl, room, column, column, 0.02, noise);
      filter.update(motion, room, seen, cyl.tile_at(truth->theta, clamp_to_band(cyl, truth->z)), rng);
      const auto e = filter.estimate();
      if (k >= 3) {
        INFO("cycle " << k);
        REQUIRE(e.defined);
        CHECK(view_angle_error(truth->theta, e.theta) < cyl.column_width());
      }
    }
    // By now resampling and injection have moved most particles onto the view (eq. 4.1, unweighted).
    const auto truth = expected_view_point(cyl, camera(120));
    const auto mean = mean_view_point(cyl, filter.particles());
    REQUIRE(mean.defined);
    CHECK(view_angle_error(truth->theta, mean.theta) < cyl.column_width());
  }
}

TEMPLATE_TEST_CASE("Injection gathers particles on the view faster than resampling alone", "[filter][closed_loop]",
                   float, double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};
  std::mt19937 world(5);
  const auto room = reorient::testing::random_room(cyl, world);
  const auto view = camera_view(Pose2<Scalar>(Scalar(0.5), Scalar(0.5), Scalar(1)), Scalar(0), Scalar(0));
  const auto truth = expected_view_point(cyl, view);
  const int column = cyl.column_at(truth->theta);
  auto near_fraction = [&](bool injection) {
    ViewFilterParams<Scalar> fp;
    fp.injection = injection;
    ViewDirectionFilter<Scalar> filter(cyl, fp);
    std::mt19937 rng(2), noise(3);
    for (int k = 0; k < 30; ++k)
      filter.update(CameraMotion<Scalar>::stationary(view), room, reorient::testing::perceive_columns(cyl, room, column, column, 0.02, noise),
                    cyl.tile_at(truth->theta, clamp_to_band(cyl, truth->z)), rng);
    int near = 0;
    for (const auto& p : filter.particles()) near += std::abs(angle_diff(p.theta, truth->theta)) < cyl.column_width();
    return near;
  };
  const int with = near_fraction(true), without = near_fraction(false);
  CHECK(with > without);
  CHECK(without >= 50);  // 2 per cycle for 30 cycles, on top of the few that started there
}

TEST_CASE("The filter is deterministic for a seed", "[filter]") {
  const Cylinderd cyl{CylinderParams<double>{}};
  std::mt19937 world(5);
  const auto room = reorient::testing::random_room(cyl, world);
  auto run = [&](unsigned seed) {
    ViewDirectionFilterd filter(cyl);
    std::mt19937 rng(seed), noise(1);
    for (int k = 0; k < 20; ++k) {
      const auto v0 = camera_view(Pose2d(0.3, 0.2, 0.1), 0.1 * (k - 1), 0.0),
                 v1 = camera_view(Pose2d(0.3, 0.2, 0.1), 0.1 * k, 0.0);
      const auto truth = expected_view_point(cyl, v1);
      const int column = cyl.column_at(truth->theta);
      filter.update(CameraMotion<double>{v0, v1}, room, reorient::testing::perceive_columns(cyl, room, column, column, 0.02, noise),
                    cyl.tile(0, column), rng);
    }
    return filter.particles();
  };
  const auto a = run(42), b = run(42), c = run(43);
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = same && a[i].theta == b[i].theta && a[i].z == b[i].z && a[i].weight == b[i].weight;
    differs = differs || a[i].theta != c[i].theta;
  }
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("The filter cycle does not allocate once warm", "[filter]") {
  const Cylinderd cyl{CylinderParams<double>{}};
  std::mt19937 world(5);
  const auto room = reorient::testing::random_room(cyl, world);
  const SymmetryGroupd field(2, Eigen::Vector2d::Zero());
  ViewDirectionFilterd filter(cyl);
  std::mt19937 rng(1), noise(2);
  const auto v0 = camera_view(Pose2d(1, 1, 0), 0.0, 0.0), v1 = camera_view(Pose2d(1, 1, 0), 0.2, 0.0);
  const auto seen = reorient::testing::perceive_columns(cyl, room, 3, 3, 0.02, noise);
  filter.update(CameraMotion<double>{v0, v1}, room, seen, cyl.tile(0, 3), rng, &field);  // warm
  long allocations = 0;
  {
    testing::CountAllocations count;
    for (int k = 0; k < 20; ++k) {
      filter.update(CameraMotion<double>{v1, v0}, room, seen, cyl.tile(0, 3), rng, &field);
      (void)filter.estimate();
    }
    allocations = count.count();
  }
  CHECK(allocations == 0);
}

TEMPLATE_TEST_CASE("The section 4.2.1 error helpers match hand-computed values", "[filter][evaluation]", float,
                   double) {
  using Scalar = TestType;
  const Cylinder<Scalar> cyl{CylinderParams<Scalar>{}};  // r = 4 m
  const Scalar pi = pi_v<Scalar>;
  CHECK(view_angle_error(pi - Scalar(0.05), -pi + Scalar(0.05)) == Approx(0.1).epsilon(1e-4));  // across the cut
  CHECK(view_wall_error(cyl, WallPoint<Scalar>{Scalar(0.1), Scalar(1.0)}, WallPoint<Scalar>{0, Scalar(0.7)}) ==
        Approx(0.5).epsilon(1e-5));  // √(0.4² + 0.3²)
  std::vector<ViewParticle<Scalar>> ps{place_view_particle(cyl, pi - Scalar(0.1), Scalar(0.6)),
                                       place_view_particle(cyl, -pi + Scalar(0.1), Scalar(1.0))};
  const auto mean = mean_view_point(cyl, ps);
  REQUIRE(mean.defined);
  CHECK(std::abs(angle_diff(mean.theta, pi)) <= Scalar(1e-5));
  CHECK(mean.z == Approx(0.8));
  CHECK(mean.r == Approx(4));
  CHECK(angular_variance(ps, mean.theta) == Approx(0.01).epsilon(1e-3));
  ErrorSeries<Scalar> s;
  s.add(Scalar(0.3));
  s.add(Scalar(0.4));
  CHECK(s.mean() == Approx(0.35));
  CHECK(s.rms() == Approx(std::sqrt(0.125)));
  CHECK(s.max() == Approx(0.4));
}

TEST_CASE("Bad filter input throws InvalidArgument naming the problem", "[filter][errors]") {
  const Cylinderd cyl{CylinderParams<double>{}};
  ViewDirectionFilterd filter(cyl);
  CHECK_THROWS_AS(filter.reset(std::vector<ViewParticle<double>>{}), InvalidArgument);
  CHECK_THROWS_WITH(filter.reset(std::vector<ViewParticle<double>>{}), Contains("particle set is empty"));
  ViewFilterParams<double> zero;
  zero.particles = 0;
  CHECK_THROWS_WITH(ViewDirectionFilterd(cyl, zero), Contains("particles must be in [1, 1000000], got 0"));
  ViewFilterParams<double> rates;
  rates.resample_rate = 0.995;
  CHECK_THROWS_WITH(ViewDirectionFilterd(cyl, rates), Contains("resample_rate + injection_rate"));
  ViewFilterParams<double> cold;
  cold.temperature = 0;
  CHECK_THROWS_WITH(ViewDirectionFilterd(cyl, cold), Contains("temperature"));
  std::vector<ViewParticle<double>> bad{place_view_particle(cyl, 0.0, 1.0)};
  bad[0].weight = -1;
  CHECK_THROWS_WITH(filter.reset(bad), Contains("weight -1"));

  // Wrong histogram count: a model for another cylinder.
  const BackgroundModel<double> small(10, 5);
  PerceivedTiles<double> seen{{0, ColourHistogram<double>::Constant(1.0 / kColourBins)}};
  CHECK_THROWS_WITH(filter.measure(small, seen, 0), Contains("10 tile histograms, the cylinder has 52"));
  CHECK_THROWS_WITH(filter.measure(std::vector<double>(51, 0.0)), Contains("51 tile distances"));
  const BackgroundModel<double> model(52, 5);
  PerceivedTiles<double> off{{52, ColourHistogram<double>::Constant(1.0 / kColourBins)}};
  CHECK_THROWS_WITH(filter.measure(model, off, 0), Contains("tile id 52 outside [0, 52)"));
  PerceivedTiles<double> nan{{3, ColourHistogram<double>::Constant(std::numeric_limits<double>::quiet_NaN())}};
  CHECK_THROWS_WITH(filter.measure(model, nan, 0), Contains("finite and non-negative"));
  CHECK_THROWS_WITH(filter.measure(model, seen, 99), Contains("view_center_tile 99"));

  // NaN poses and camera views.
  const double qnan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(camera_view(Pose2d(qnan, 0, 0), 0.0, 0.0), InvalidArgument);
  CHECK_THROWS_WITH(camera_view(Pose2d(0, 0, 0), qnan, 0.0), Contains("head_yaw must be finite"));
  auto v = view_at<double>(0, 0, 0.5, 0, 0);
  v.center.x() = qnan;
  std::mt19937 rng(1);
  CHECK_THROWS_WITH(filter.predict(CameraMotion<double>::stationary(v), rng), Contains("centre must be finite"));
  ViewMotionParams<double> noise;
  noise.alpha = -0.1;
  CHECK_THROWS_WITH(ViewMotion<double>(cyl, noise), Contains("alpha must be finite and >= 0"));
}
