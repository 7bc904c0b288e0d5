#include "reorient/sim/people.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "reorient/error.hpp"

namespace reorient::sim {
namespace {

/// Uniform in [a, b) from one raw 32-bit draw (our mapping, as in room.cpp).
double uniform01(std::mt19937& g) { return double(g()) * (1.0 / 4294967296.0); }

/// Uniform integer in [lo, hi].
int uniform_int(std::mt19937& g, int lo, int hi) {
  const int n = hi - lo + 1;
  const int k = static_cast<int>(std::floor(uniform01(g) * double(n)));
  return lo + std::min(k, n - 1);
}

/// N(0, 1), approximately: the sum of twelve uniforms minus 6 (Irwin–Hall) has mean 0 and variance 1
/// exactly, tails cut at ±6 σ. The sum of twelve 32-bit fractions is exact in a double, so unlike
/// Box–Muller (log, cos) it is the same on every platform.
double standard_normal(std::mt19937& g) {
  double s = 0;
  for (int i = 0; i < 12; ++i) s += uniform01(g);
  return s - 6.0;
}

/// A palette entry varied per person: brightness by ±v, each channel by another ±v/3.
Bgr varied(std::mt19937& g, const std::vector<Bgr>& palette, double v) {
  const Bgr& base = palette[static_cast<std::size_t>(uniform_int(g, 0, int(palette.size()) - 1))];
  const double k = 1 + v * (2 * uniform01(g) - 1);
  const auto channel = [&](double c) { return std::min(255.0, c * k * (1 + v / 3 * (2 * uniform01(g) - 1))); };
  Bgr out;
  out.b = channel(base.b);
  out.g = channel(base.g);
  out.r = channel(base.r);
  return out;
}

void validate_list(const std::vector<Bgr>& list, const char* name) {
  REORIENT_CHECK(!list.empty(), "ClothingPalette: ", name, " must not be empty");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Bgr& c = list[i];
    for (const double v : {c.b, c.g, c.r})
      REORIENT_CHECK(std::isfinite(v) && v >= 0 && v <= 255, "ClothingPalette: ", name, " colour ", i,
                     " must have channels in [0, 255], got (", c.b, ", ", c.g, ", ", c.r, ")");
  }
}

/// An axis-aligned rectangle by its min and max corners.
struct Box {
  Eigen::Vector2d lo, hi;
};

}  // namespace

// BGR. Trousers: dark and muted, as most people wear them.
std::vector<Bgr> ClothingPalette::default_trousers() {
  return {{90, 55, 40},    {140, 95, 70},    {60, 35, 30},  // jeans dark and mid blue, navy
          {25, 25, 28},    {60, 60, 62},     {110, 108, 105},  // black, charcoal, mid grey
          {110, 150, 170}, {45, 65, 90}};                      // khaki, brown
}

// Shirts: neutrals and every hue, saturated ones included (team shirts, jackets).
std::vector<Bgr> ClothingPalette::default_shirts() {
  return {{235, 235, 235}, {180, 180, 180}, {30, 30, 30},   {90, 40, 30},   // white, light grey, black, navy
          {35, 30, 200},   {30, 120, 235},  {50, 210, 235}, {60, 150, 40},  // red, orange, yellow, green
          {140, 140, 20},  {220, 160, 90},  {190, 70, 40},  {150, 50, 110},  // teal, sky, royal blue, purple
          {170, 120, 230}, {45, 30, 120},   {50, 110, 110}, {150, 190, 210}};  // pink, maroon, olive, beige
}

// Heads: skin tones from light to dark, and hair for people facing away.
std::vector<Bgr> ClothingPalette::default_heads() {
  return {{170, 200, 240}, {145, 180, 225}, {110, 145, 195}, {75, 110, 160}, {50, 75, 115}, {35, 50, 75},
          {20, 20, 25},    {25, 40, 60},    {110, 170, 200}, {150, 150, 150}};  // black, brown, blond, grey hair
}

void ClothingPalette::validate() const {
  validate_list(trousers, "trousers");
  validate_list(shirts, "shirts");
  validate_list(heads, "heads");
  REORIENT_CHECK(std::isfinite(variation) && variation >= 0 && variation <= 0.5,
                 "ClothingPalette: variation must be in [0, 0.5], got ", variation);
}

void CrowdParams::validate() const {
  using std::isfinite;
  REORIENT_CHECK(count_min >= 0, "CrowdParams: count_min must be >= 0, got ", count_min);
  REORIENT_CHECK(count_max >= count_min && count_max <= 1000, "CrowdParams: count_max must be in [count_min (",
                 count_min, "), 1000], got ", count_max);
  REORIENT_CHECK(isfinite(height_mean) && height_mean >= person_height_min && height_mean <= person_height_max,
                 "CrowdParams: height_mean must be in [", person_height_min, ", ", person_height_max, "] m, got ",
                 height_mean);
  REORIENT_CHECK(isfinite(height_sd) && height_sd >= 0 && height_sd <= 1,
                 "CrowdParams: height_sd must be in [0, 1] m, got ", height_sd);
  REORIENT_CHECK(isfinite(speed_min) && speed_min >= 0, "CrowdParams: speed_min must be >= 0 m/s, got ", speed_min);
  REORIENT_CHECK(isfinite(speed_max) && speed_max >= speed_min && speed_max <= 10,
                 "CrowdParams: speed_max must be in [speed_min (", speed_min, "), 10] m/s, got ", speed_max);
  REORIENT_CHECK(isfinite(standing_fraction) && standing_fraction >= 0 && standing_fraction <= 1,
                 "CrowdParams: standing_fraction must be in [0, 1], got ", standing_fraction);
  REORIENT_CHECK(isfinite(keep_out) && keep_out >= 0, "CrowdParams: keep_out must be >= 0 m, got ", keep_out);
  REORIENT_CHECK(isfinite(wall_clearance) && wall_clearance >= 0,
                 "CrowdParams: wall_clearance must be >= 0 m, got ", wall_clearance);
}

Crowd::Crowd(const Room& room, const Eigen::Vector2d& lines_half_extent, const Eigen::Vector2d& field_center,
             const CrowdParams& params, std::uint32_t seed, const ClothingPalette& clothing)
    : rng_(seed) {
  params.validate();
  clothing.validate();
  REORIENT_CHECK(lines_half_extent.allFinite() && lines_half_extent.x() > 0 && lines_half_extent.y() > 0,
                 "Crowd: lines_half_extent must be > 0 m, got (", lines_half_extent.x(), ", ", lines_half_extent.y(),
                 ")");
  REORIENT_CHECK(field_center.allFinite(), "Crowd: field_center must be finite, got (", field_center.x(), ", ",
                 field_center.y(), ")");
  // Bounds for a centre, so that the whole footprint keeps out of the field and off the walls.
  const double r = Person{}.radius;
  const Eigen::Vector2d grow = Eigen::Vector2d::Constant(params.keep_out + r);
  inner_lo_ = field_center - lines_half_extent - grow;
  inner_hi_ = field_center + lines_half_extent + grow;
  const double shrink = params.wall_clearance + r;
  outer_lo_ = Eigen::Vector2d(room.x_min() + shrink, room.y_min() + shrink);
  outer_hi_ = Eigen::Vector2d(room.x_max() - shrink, room.y_max() - shrink);
  // Every side strip must have width, or walkers could not get round the field.
  REORIENT_CHECK((outer_lo_.array() < inner_lo_.array()).all() && (outer_hi_.array() > inner_hi_.array()).all(),
                 "Crowd: no room for people between the lines' rectangle grown by keep_out (", params.keep_out,
                 " m) and the walls [", room.x_min(), ", ", room.x_max(), "] x [", room.y_min(), ", ", room.y_max(),
                 "] m shrunk by wall_clearance (", params.wall_clearance, " m), with their radius ", r, " m");

  const int n = uniform_int(rng_, params.count_min, params.count_max);
  people_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Person p;
    p.center = draw_in_band();
    p.height = std::min(person_height_max,
                        std::max(person_height_min, params.height_mean + params.height_sd * standard_normal(rng_)));
    p.trousers = varied(rng_, clothing.trousers, clothing.variation);
    p.shirt = varied(rng_, clothing.shirts, clothing.variation);
    p.head = varied(rng_, clothing.heads, clothing.variation);
    people_.push_back(p);
    // Drawn for everyone, so that the standing fraction does not change who stands where in what.
    speed_.push_back(params.speed_min + (params.speed_max - params.speed_min) * uniform01(rng_));
  }
  // The first ones stand: their order carries nothing, as everyone is placed independently.
  const auto standing = static_cast<std::size_t>(std::lround(params.standing_fraction * n));
  routes_.resize(people_.size());
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (i < standing) {
      speed_[i] = 0;
      continue;
    }
    routes_[i] = route(people_[i].center, draw_in_band());
  }
}

double Crowd::speed(std::size_t i) const {
  REORIENT_CHECK(i < people_.size(), "Crowd::speed: person ", i, " out of ", people_.size());
  return speed_[i];
}

void Crowd::step(double dt) {
  REORIENT_CHECK(std::isfinite(dt) && dt >= 0, "Crowd::step: dt must be >= 0 s, got ", dt);
  for (std::size_t i = 0; i < people_.size(); ++i) {
    if (speed_[i] == 0) continue;
    Eigen::Vector2d& at = people_[i].center;
    std::vector<Eigen::Vector2d>& ahead = routes_[i];
    double left = speed_[i] * dt;
    // A bound on waypoints per step, so that a degenerate band (all routes of zero length) cannot hang.
    for (int guard = 0; left > 0 && guard < 64; ++guard) {
      if (ahead.empty()) ahead = route(at, draw_in_band());
      const Eigen::Vector2d to = ahead.front() - at;
      const double len = to.norm();
      if (len <= left) {
        at = ahead.front();
        ahead.erase(ahead.begin());
        left -= len;
      } else {
        at += (left / len) * to;
        left = 0;
      }
    }
  }
}

double Crowd::uniform(double a, double b) { return a + (b - a) * uniform01(rng_); }

Eigen::Vector2d Crowd::draw_in_band() {
  // Four disjoint rectangles tile the band: the full-height strips right and left of the inner rectangle,
  // and the parts of the top and bottom strips between them. Pick one by area, then a point in it.
  const Eigen::Vector2d &il = inner_lo_, &ih = inner_hi_, &ol = outer_lo_, &oh = outer_hi_;
  const std::array<Box, 4> tiles{{{Eigen::Vector2d(ih.x(), ol.y()), oh},
                                  {Eigen::Vector2d(il.x(), ih.y()), Eigen::Vector2d(ih.x(), oh.y())},
                                  {ol, Eigen::Vector2d(il.x(), oh.y())},
                                  {Eigen::Vector2d(il.x(), ol.y()), Eigen::Vector2d(ih.x(), il.y())}}};
  std::array<double, 4> area{};
  double total = 0;
  for (std::size_t k = 0; k < 4; ++k) total += area[k] = (tiles[k].hi - tiles[k].lo).prod();
  double u = uniform(0, total);
  std::size_t k = 0;
  while (k < 3 && u >= area[k]) u -= area[k++];
  const Box& b = tiles[k];
  const double x = uniform(b.lo.x(), b.hi.x());
  return Eigen::Vector2d(x, uniform(b.lo.y(), b.hi.y()));
}

Eigen::Vector2d Crowd::draw_in_corner(int k) {
  const bool east = k == 0 || k == 3, north = k == 0 || k == 1;
  const double x = east ? uniform(inner_hi_.x(), outer_hi_.x()) : uniform(outer_lo_.x(), inner_lo_.x());
  const double y = north ? uniform(inner_hi_.y(), outer_hi_.y()) : uniform(outer_lo_.y(), inner_lo_.y());
  return Eigen::Vector2d(x, y);
}

std::vector<Eigen::Vector2d> Crowd::route(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  // Side strips (counter-clockwise like the walls): 0 x ≥ inner max x, 1 y ≥ inner max y, 2 x ≤ inner
  // min x, 3 y ≤ inner min y. A point in a corner square lies in two. The tolerance keeps a walker that
  // rounding left an ulp inside the inner rectangle on its strip.
  constexpr double eps = 1e-9;
  const auto sides = [&](const Eigen::Vector2d& a) {
    return std::array<bool, 4>{a.x() >= inner_hi_.x() - eps, a.y() >= inner_hi_.y() - eps,
                               a.x() <= inner_lo_.x() + eps, a.y() <= inner_lo_.y() + eps};
  };
  const auto sp = sides(p), sq = sides(q);
  const auto corner_centre = [&](int k) {
    const bool east = k == 0 || k == 3, north = k == 0 || k == 1;
    return Eigen::Vector2d(east ? 0.5 * (inner_hi_.x() + outer_hi_.x()) : 0.5 * (outer_lo_.x() + inner_lo_.x()),
                           north ? 0.5 * (inner_hi_.y() + outer_hi_.y()) : 0.5 * (outer_lo_.y() + inner_lo_.y()));
  };
  // The corners a route passes: counter-clockwise from strip a to b, corners a, a + 1, …, b − 1;
  // clockwise, corners a − 1, a − 2, …, b. Fewest corners first, then the shorter way by the squares' centres.
  std::vector<int> best;
  double best_len = 0;
  bool found = false;
  for (int a = 0; a < 4; ++a) {
    if (!sp[static_cast<std::size_t>(a)]) continue;
    for (int b = 0; b < 4; ++b) {
      if (!sq[static_cast<std::size_t>(b)]) continue;
      for (const int dir : {1, -1}) {
        const int steps = ((dir > 0 ? b - a : a - b) + 4) % 4;
        std::vector<int> corners;
        for (int s = 0; s < steps; ++s) corners.push_back(dir > 0 ? (a + s) % 4 : (a - 1 - s + 8) % 4);
        double len = 0;
        Eigen::Vector2d prev = p;
        for (const int c : corners) len += (corner_centre(c) - prev).norm(), prev = corner_centre(c);
        len += (q - prev).norm();
        if (!found || corners.size() < best.size() || (corners.size() == best.size() && len < best_len))
          best = corners, best_len = len, found = true;
      }
    }
  }
  std::vector<Eigen::Vector2d> path;
  for (const int c : best) path.push_back(draw_in_corner(c));
  path.push_back(q);
  return path;
}

}  // namespace reorient::sim
