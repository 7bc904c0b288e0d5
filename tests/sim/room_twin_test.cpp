// Twin similarity of generated rooms: 0 keeps the asymmetric rooms of earlier versions byte for byte,
// 1 makes the hall symmetric under the field's half turn, values between twin a controlled share of items.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "reorient/error.hpp"
#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"
#include "support/render_fixtures.hpp"

using namespace reorient;
using Catch::Contains;
using reorient::testing::clean;
using reorient::testing::field;
using reorient::testing::mean_abs_diff;

namespace {

sim::RoomParams with_similarity(double s) {
  sim::RoomParams p;
  p.twin_similarity = s;
  return p;
}

/// FNV-1a over the bit patterns of everything a room holds: equal fingerprints mean byte-identical rooms.
struct Fingerprint {
  std::uint64_t h{1469598103934665603ull};
  void add(double d) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  void add(const reorient::sim::Bgr& c) { add(c.b), add(c.g), add(c.r); }
};
std::uint64_t fingerprint(const reorient::sim::Room& r) {
  Fingerprint f;
  f.add(r.x_min()), f.add(r.x_max()), f.add(r.y_min()), f.add(r.y_max()), f.add(r.height());
  for (int w = 0; w < 4; ++w) f.add(r.wall_base_colour(w));
  f.add(r.floor_colour()), f.add(r.ceiling_colour());
  for (const auto& it : r.items()) {
    f.add(double(static_cast<int>(it.kind))), f.add(double(it.wall)), f.add(it.s0), f.add(it.s1), f.add(it.z0),
        f.add(it.z1), f.add(it.colour), f.add(it.accent), f.add(double(it.pattern));
  }
  return f.h;
}

}  // namespace

TEST_CASE("Twin similarity 0 gives the rooms of earlier versions byte for byte", "[sim][room][twin]") {
  // Fingerprints of the rooms generated before twin_similarity existed: the default path must not change.
  struct Golden {
    std::uint32_t seed;
    std::uint64_t fingerprint;
    std::size_t items;
  };
  const std::vector<Golden> golden{{0u, 0x8ab2e820e106579cull, 36},  {1u, 0xef9b1289fa8be23dull, 21},
                                   {7u, 0xd4361fdb18920f94ull, 26},  {11u, 0x818d529f63761cfaull, 27},
                                   {12345u, 0xdf339bd1cde1e50dull, 29}, {4000000000u, 0x155bd5528568701cull, 26}};
  for (const Golden& g : golden) {
    INFO("seed " << g.seed);
    const auto a = sim::Room::generate(field(), g.seed);
    const auto b = sim::Room::generate(field(), g.seed, with_similarity(0));
    CHECK(a.items().size() == g.items);
    CHECK(fingerprint(a) == g.fingerprint);
    CHECK(fingerprint(b) == g.fingerprint);
  }
}

TEST_CASE("Twin similarity 1 makes the hall symmetric under the half turn", "[sim][room][twin]") {
  const Eigen::Vector2d carpet = field().carpet_half_extent();
  for (std::uint32_t seed : {2u, 8u, 31u}) {
    INFO("seed " << seed);
    const auto r = sim::Room::generate(field(), seed, with_similarity(1));
    const auto r0 = sim::Room::generate(field(), seed);
    CHECK(r.x_max() - carpet.x() == Approx(-r.x_min() - carpet.x()).margin(1e-12));
    CHECK(r.y_max() - carpet.y() == Approx(-r.y_min() - carpet.y()).margin(1e-12));
    // Blending the margins keeps the wall lengths.
    CHECK(r.wall_length(0) == Approx(r0.wall_length(0)).margin(1e-12));
    CHECK(r.wall_length(1) == Approx(r0.wall_length(1)).margin(1e-12));
    // Every item has its twin.
    CHECK(r.items().size() == 2 * r0.items().size());
    for (int w = 0; w < 4; ++w) {
      const int o = (w + 2) % 4;
      const double len = r.wall_length(w);
      for (int i = 0; i <= 200; ++i) {
        const double s = len * (i + 0.37) / 201.0;
        // The half turn maps wall w at s onto wall w + 2 at the same s.
        const Eigen::Vector3d p = r.wall_to_world(w, s, 1.0), q = r.wall_to_world(o, s, 1.0);
        CHECK(q.x() == Approx(-p.x()).margin(1e-9));
        CHECK(q.y() == Approx(-p.y()).margin(1e-9));
        for (int j = 0; j <= 30; ++j) {
          const double z = r.height() * (j + 0.21) / 31.0;
          const sim::Bgr a = r.wall_colour(w, s, z), b = r.wall_colour(o, s, z);
          const double d = std::abs(a.b - b.b) + std::abs(a.g - b.g) + std::abs(a.r - b.r);
          if (d > 1e-9) FAIL_CHECK("wall " << w << " s " << s << " z " << z << " differs by " << d);
        }
      }
    }
  }
}

TEST_CASE("Twin similarity 0.5 twins about half of the items and keeps the originals", "[sim][room][twin]") {
  for (std::uint32_t seed : {3u, 5u, 9u, 21u}) {
    INFO("seed " << seed);
    const auto r0 = sim::Room::generate(field(), seed);
    const auto r = sim::Room::generate(field(), seed, with_similarity(0.5));
    const double n0 = static_cast<double>(r0.items().size());
    const double twins = static_cast<double>(r.items().size()) - n0;
    CHECK(twins >= 0.2 * n0);
    CHECK(twins <= 0.8 * n0);
    // Each twin follows its original on the opposite wall with the same span, heights, colours and pattern.
    std::size_t k = 0, originals = 0;
    for (std::size_t i = 0; i < r.items().size(); ++i, ++originals) {
      const sim::WallItem& it = r.items()[i];
      REQUIRE(originals < r0.items().size());
      const sim::WallItem& o = r0.items()[originals];
      CHECK(it.kind == o.kind);
      CHECK(it.wall == o.wall);
      CHECK(it.pattern == o.pattern);
      CHECK(it.s0 == Approx(o.s0).margin(1e-9));
      if (i + 1 < r.items().size()) {
        const sim::WallItem& t = r.items()[i + 1];
        if (t.wall == (it.wall + 2) % 4 && t.pattern == it.pattern && t.s0 == it.s0 && t.s1 == it.s1 &&
            t.z0 == it.z0 && t.z1 == it.z1 && t.colour.b == it.colour.b && t.accent.r == it.accent.r) {
          ++k;
          ++i;
        }
      }
    }
    CHECK(originals == r0.items().size());
    CHECK(static_cast<double>(k) == twins);
    // Opposite margins and paints moved halfway towards each other, not all the way.
    const Eigen::Vector2d carpet = field().carpet_half_extent();
    const double hi0 = r0.x_max() - carpet.x(), lo0 = -r0.x_min() - carpet.x();
    const double hi = r.x_max() - carpet.x(), lo = -r.x_min() - carpet.x();
    CHECK(hi - lo == Approx(0.5 * (hi0 - lo0)).margin(1e-9));
    const sim::Bgr a0 = r0.wall_base_colour(0), b0 = r0.wall_base_colour(2);
    const sim::Bgr a = r.wall_base_colour(0), b = r.wall_base_colour(2);
    CHECK(a.g - b.g == Approx(0.5 * (a0.g - b0.g)).margin(1e-9));
  }
}

TEST_CASE("Out of domain twin similarities are rejected naming twin_similarity", "[sim][room][twin]") {
  for (double s : {-0.1, 1.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    INFO("s " << s);
    CHECK_THROWS_AS(sim::Room::generate(field(), 1, with_similarity(s)), InvalidArgument);
    CHECK_THROWS_WITH(sim::Room::generate(field(), 1, with_similarity(s)), Contains("twin_similarity"));
  }
  CHECK_NOTHROW(sim::Room::generate(field(), 1, with_similarity(1)));
}

TEST_CASE("With twin similarity 1 a pose and its twin render nearly the same room", "[sim][renderer][twin]") {
  const auto cam = PinholeCamerad::nao_v4(320, 240);
  const auto group = field().symmetry_group();
  const cv::Rect upper(0, 0, 320, 110);
  for (std::uint32_t seed : {8u, 13u}) {
    const sim::World asym(field(), sim::Room::generate(field(), seed));
    const sim::World sym(field(), sim::Room::generate(field(), seed, with_similarity(1)));
    for (const Pose2d& pose : {Pose2d(-1.5, 0.6, 0.4), Pose2d(1.0, -1.2, 2.5), Pose2d(-0.5, 1.5, -1.2)}) {
      const Pose2d twin = group.apply(1, pose);
      const auto diff = [&](const sim::World& w) {
        const cv::Mat a = sim::render(w, pose, 0, -0.05, cam, CameraMount<double>{}, clean(), 1);
        const cv::Mat b = sim::render(w, twin, 0, -0.05, cam, CameraMount<double>{}, clean(), 1);
        return mean_abs_diff(a(upper), b(upper));
      };
      const double d0 = diff(asym), d1 = diff(sym);
      INFO("seed " << seed << ", pose " << pose << ": similarity 0 " << d0 << ", similarity 1 " << d1);
      CHECK(d0 > 5);
      CHECK(d1 < 0.5 * d0);
      CHECK(d1 < 1.0);  // in fact identical: the twin sees the same walls at the same wall coordinates
    }
  }
}
