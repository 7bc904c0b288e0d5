#include "reorient/sim/room.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/sim/panorama.hpp"

namespace reorient::sim {
namespace {

/// Uniform in [a, b) from one raw 32-bit draw: mt19937's output sequence is fixed by the standard, this
/// mapping is ours, so a seed gives the same room with every standard library.
double uniform(std::mt19937& g, double a, double b) { return a + (b - a) * (double(g()) * (1.0 / 4294967296.0)); }

/// Uniform integer in [lo, hi].
int uniform_int(std::mt19937& g, int lo, int hi) {
  const int n = hi - lo + 1;
  int k = static_cast<int>(std::floor(uniform(g, 0.0, double(n))));
  return lo + std::min(k, n - 1);
}

/// A 32-bit integer hash (the finaliser of MurmurHash3) for stateless patterns inside items.
std::uint32_t mix(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}
std::uint32_t hash3(std::uint32_t seed, int a, int b) {
  return mix(seed ^ mix(static_cast<std::uint32_t>(a) * 0x9e3779b1u ^ mix(static_cast<std::uint32_t>(b) + 0x7f4a7c15u)));
}
double unit(std::uint32_t h) { return double(h) * (1.0 / 4294967296.0); }

/// HSV (h in [0, 1), s, v in [0, 1]) → BGR 0…255.
Bgr hsv(double h, double s, double v) {
  const double hh = (h - std::floor(h)) * 6.0;
  const int i = static_cast<int>(hh) % 6;
  const double f = hh - std::floor(hh);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  return Bgr{255 * b, 255 * g, 255 * r};
}

Bgr scale(const Bgr& c, double k) { return Bgr{c.b * k, c.g * k, c.r * k}; }

/// Plausible wall paints: off-white, beige, light grey, pale blue, pale green, brick, concrete, wood panel.
const std::array<Bgr, 8> kWallPalette{{{225, 228, 230},
                                       {170, 200, 215},
                                       {175, 175, 170},
                                       {215, 180, 150},
                                       {165, 200, 170},
                                       {70, 85, 150},
                                       {135, 140, 140},
                                       {60, 105, 150}}};
const std::array<Bgr, 4> kFloorPalette{{{90, 90, 92}, {60, 100, 140}, {120, 115, 110}, {70, 70, 110}}};
const std::array<Bgr, 3> kCeilingPalette{{{215, 215, 215}, {190, 195, 200}, {160, 160, 160}}};

/// Saturated poster colours: any hue, high saturation.
Bgr saturated(std::mt19937& g) { return hsv(uniform(g, 0, 1), uniform(g, 0.7, 1.0), uniform(g, 0.6, 1.0)); }

/// Clothing of a spectator cell: mostly muted, sometimes bright, any hue.
Bgr clothing(std::uint32_t h) {
  const double value = 0.25 + 0.7 * unit(mix(h + 3));
  const double sat = unit(mix(h + 7)) < 0.4 ? 0.8 : 0.15 + 0.4 * unit(mix(h + 11));
  return hsv(unit(h), sat, value);
}

}  // namespace


void RoomParams::validate() const {
  using std::isfinite;
  REORIENT_CHECK(isfinite(min_margin) && min_margin > 0, "RoomParams: min_margin must be > 0 m, got ", min_margin);
  REORIENT_CHECK(isfinite(max_margin) && max_margin >= min_margin,
                 "RoomParams: max_margin must be >= min_margin (", min_margin, " m), got ", max_margin);
  REORIENT_CHECK(isfinite(height) && height >= 2.5,
                 "RoomParams: height must be >= 2.5 m (doors are 2 m, windows reach 2.4 m), got ", height);
  const auto range = [](const char* name, const CountRange& r) {
    REORIENT_CHECK(r.min >= 0 && r.max >= r.min && r.max <= 1000, "RoomParams: ", name,
                   " must satisfy 0 <= min <= max <= 1000, got [", r.min, ", ", r.max, "]");
  };
  range("posters", posters);
  range("doors", doors);
  range("windows", windows);
  range("furniture", furniture);
  range("spectator_bands", spectator_bands);
  REORIENT_CHECK(isfinite(lighting_bottom) && lighting_bottom > 0 && isfinite(lighting_top) && lighting_top > 0,
                 "RoomParams: lighting factors must be > 0, got bottom ", lighting_bottom, ", top ", lighting_top);
  REORIENT_CHECK(isfinite(twin_similarity) && twin_similarity >= 0 && twin_similarity <= 1,
                 "RoomParams: twin_similarity must be in [0, 1], got ", twin_similarity);
}

Room Room::generate(const SplFieldModel<double>& field, std::uint32_t seed, const RoomParams& params) {
  return generate(field.carpet_half_extent(), seed, params);
}

Room Room::generate(const Eigen::Vector2d& carpet, std::uint32_t seed, const RoomParams& params) {
  params.validate();
  REORIENT_CHECK(carpet.allFinite() && carpet.x() > 0 && carpet.y() > 0,
                 "Room::generate: carpet half extent must be > 0 m, got (", carpet.x(), ", ", carpet.y(), ")");
  std::mt19937 g(seed);
  Room room;
  room.seed_ = seed;
  room.height_ = params.height;
  // Each wall gets its own margin: the hall is off-centre, as real halls rarely centre a field.
  room.x_max_ = carpet.x() + uniform(g, params.min_margin, params.max_margin);
  room.y_max_ = carpet.y() + uniform(g, params.min_margin, params.max_margin);
  room.x_min_ = -(carpet.x() + uniform(g, params.min_margin, params.max_margin));
  room.y_min_ = -(carpet.y() + uniform(g, params.min_margin, params.max_margin));
  const double twin_s = params.twin_similarity;
  if (twin_s > 0) {
    // Opposite margins towards their mean: the sum, and so every wall length, stays, only the carpet's
    // place in the hall moves towards the centre (s = 1: centred, so the half turn maps the hall onto itself).
    const auto blend_pair = [twin_s](double& hi, double& lo, double half) {
      const double m_hi = hi - half, m_lo = -lo - half, mean = 0.5 * (m_hi + m_lo);
      hi = half + (m_hi + twin_s * (mean - m_hi));
      lo = -(half + (m_lo + twin_s * (mean - m_lo)));
    };
    blend_pair(room.x_max_, room.x_min_, carpet.x());
    blend_pair(room.y_max_, room.y_min_, carpet.y());
  }

  // Base colours: opposite walls (0/2, 1/3) always differ, so no wall looks like its 180° twin.
  const int n = static_cast<int>(kWallPalette.size());
  std::array<int, 4> idx{};
  idx[0] = uniform_int(g, 0, n - 1);
  idx[1] = uniform_int(g, 0, n - 1);
  idx[2] = (idx[0] + uniform_int(g, 1, n - 1)) % n;
  idx[3] = (idx[1] + uniform_int(g, 1, n - 1)) % n;
  for (int w = 0; w < 4; ++w) {
    // A little per-wall brightness spread: walls with windows or lamps differ in light.
    room.base_[static_cast<std::size_t>(w)] =
        scale(kWallPalette[static_cast<std::size_t>(idx[static_cast<std::size_t>(w)])], uniform(g, 0.88, 1.05));
  }
  if (twin_s > 0) {
    // Each wall's paint moves s/2 of the way towards its opposite's, so s = 1 gives both the same mean paint.
    const double k = 0.5 * twin_s;
    for (std::size_t w = 0; w < 2; ++w) {
      const Bgr a = room.base_[w], b = room.base_[w + 2];
      const auto mixc = [k](const Bgr& x, const Bgr& y) {
        return Bgr{x.b + k * (y.b - x.b), x.g + k * (y.g - x.g), x.r + k * (y.r - x.r)};
      };
      room.base_[w] = mixc(a, b);
      room.base_[w + 2] = mixc(b, a);
    }
  }
  room.floor_ = kFloorPalette[static_cast<std::size_t>(uniform_int(g, 0, int(kFloorPalette.size()) - 1))];
  room.ceiling_ = kCeilingPalette[static_cast<std::size_t>(uniform_int(g, 0, int(kCeilingPalette.size()) - 1))];
  room.light_bottom_ = params.lighting_bottom;
  room.light_top_ = params.lighting_top;

  // Picks a wall with probability proportional to its length and a span [s0, s1) of width w on it.
  const double perimeter = 2 * (room.x_max_ - room.x_min_) + 2 * (room.y_max_ - room.y_min_);
  auto place = [&](WallItem& it, double width) {
    double u = uniform(g, 0, perimeter);
    int w = 0;
    while (w < 3 && u >= room.wall_length(w)) u -= room.wall_length(w++);
    const double len = room.wall_length(w);
    width = std::min(width, 0.9 * len);
    it.wall = w;
    it.s0 = uniform(g, 0, len - width);
    it.s1 = it.s0 + width;
  };
  const double h = params.height;
  auto add = [&](WallItemKind kind, const CountRange& count, auto&& shape) {
    const int k = uniform_int(g, count.min, count.max);
    for (int i = 0; i < k; ++i) {
      WallItem it;
      it.kind = kind;
      shape(it);
      it.pattern = g();
      room.items_.push_back(it);
    }
  };
  add(WallItemKind::furniture, params.furniture, [&](WallItem& it) {
    // Benches, cabinets, tables: low, wide, brownish or grey.
    place(it, uniform(g, 1.0, 3.0));
    it.z0 = 0;
    it.z1 = uniform(g, 0.4, 1.0);
    it.colour = uniform(g, 0, 1) < 0.5 ? hsv(uniform(g, 0.05, 0.11), uniform(g, 0.4, 0.7), uniform(g, 0.3, 0.6))
                                       : hsv(uniform(g, 0, 1), uniform(g, 0, 0.15), uniform(g, 0.3, 0.7));
    it.accent = scale(it.colour, 0.6);
  });
  add(WallItemKind::door, params.doors, [&](WallItem& it) {
    // Dark doors, floor to 2 m, with a lighter frame.
    place(it, uniform(g, 0.9, 1.3));
    it.z0 = 0;
    it.z1 = 2.0;
    it.colour = hsv(uniform(g, 0, 1), uniform(g, 0.1, 0.5), uniform(g, 0.12, 0.3));
    it.accent = hsv(0, 0, uniform(g, 0.5, 0.8));
  });
  add(WallItemKind::window, params.windows, [&](WallItem& it) {
    // Bright panes (daylight, overexposed) with dark mullions.
    place(it, uniform(g, 1.0, 2.5));
    it.z0 = uniform(g, 0.9, 1.3);
    it.z1 = std::min(h - 0.1, it.z0 + uniform(g, 0.9, 1.3));
    it.colour = hsv(uniform(g, 0.5, 0.62), uniform(g, 0.05, 0.2), uniform(g, 0.9, 1.0));
    it.accent = hsv(0, 0, uniform(g, 0.2, 0.4));
  });
  add(WallItemKind::poster, params.posters, [&](WallItem& it) {
    // Saturated posters and banners with a stripe of a second colour.
    place(it, uniform(g, 0.6, 1.6));
    it.z0 = uniform(g, 0.5, 1.3);
    it.z1 = std::min(h - 0.1, it.z0 + uniform(g, 0.6, 1.4));
    it.colour = saturated(g);
    it.accent = saturated(g);
  });
  add(WallItemKind::spectators, params.spectator_bands, [&](WallItem& it) {
    // A low band of standing people: cells of clothing colours with heads on top.
    place(it, uniform(g, 2.0, 6.0));
    it.z0 = 0;
    it.z1 = uniform(g, 1.5, 1.8);
    it.colour = Bgr{};
    it.accent = Bgr{};
  });
  // Painting order: posters on the bare wall, then the openings cut through it (windows, doors), then
  // what stands in front of it (furniture, spectators). Generation order stays fixed (it fixes the draws).
  const auto rank = [](WallItemKind k) {
    switch (k) {
      case WallItemKind::poster: return 0;
      case WallItemKind::window: return 1;
      case WallItemKind::door: return 2;
      case WallItemKind::furniture: return 3;
      case WallItemKind::spectators: return 4;
    }
    return 5;
  };
  std::stable_sort(room.items_.begin(), room.items_.end(),
                   [&](const WallItem& a, const WallItem& b) { return rank(a.kind) < rank(b.kind); });
  if (twin_s > 0) {
    // Twins come from their own generator, so the main sequence above is the same for every similarity.
    // The half turn maps wall w at s onto wall w + 2 at the same s (see the file comment), so a twin keeps
    // the span, heights, colours and pattern seed: its pixels equal the original's. Painting it right after
    // its original keeps the painting order of both walls the mirror of each other.
    std::mt19937 tg(mix(seed ^ 0x6a09e667u));
    std::vector<WallItem> with_twins;
    with_twins.reserve(2 * room.items_.size());
    for (const WallItem& it : room.items_) {
      with_twins.push_back(it);
      if (uniform(tg, 0, 1) < twin_s) {
        WallItem twin = it;
        twin.wall = (it.wall + 2) % 4;
        with_twins.push_back(twin);
      }
    }
    room.items_ = std::move(with_twins);
  }
  for (std::size_t i = 0; i < room.items_.size(); ++i)
    room.by_wall_[static_cast<std::size_t>(room.items_[i].wall)].push_back(static_cast<int>(i));
  return room;
}

Room Room::generate(const Eigen::Vector2d& carpet, const Eigen::Vector2d& center, std::uint32_t seed,
                    const RoomParams& params) {
  REORIENT_CHECK(center.allFinite(), "Room::generate: carpet centre must be finite, got (", center.x(), ", ",
                 center.y(), ")");
  Room room = generate(carpet, seed, params);
  room.x_min_ += center.x();
  room.x_max_ += center.x();
  room.y_min_ += center.y();
  room.y_max_ += center.y();
  return room;
}

Room Room::photographed(const Room& geometry, std::shared_ptr<const Panorama> photo, double yaw,
                        double capture_height) {
  REORIENT_CHECK(photo != nullptr, "Room::photographed: no panorama");
  REORIENT_CHECK(std::isfinite(yaw), "Room::photographed: yaw must be finite, got ", yaw);
  REORIENT_CHECK(std::isfinite(capture_height) && capture_height > 0 && capture_height < geometry.height_,
                 "Room::photographed: capture_height must be in (0, ", geometry.height_, ") m, got ", capture_height);
  Room room;
  room.seed_ = geometry.seed_;
  room.x_min_ = geometry.x_min_, room.x_max_ = geometry.x_max_;
  room.y_min_ = geometry.y_min_, room.y_max_ = geometry.y_max_;
  room.height_ = geometry.height_;
  room.photo_ = std::move(photo);
  room.photo_yaw_ = yaw;
  room.capture_ = Eigen::Vector3d(room.center().x(), room.center().y(), capture_height);
  return room;
}

Bgr Room::photo_colour(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - capture_;
  const double heading = std::atan2(d.y(), d.x()) - photo_yaw_;
  const double elevation = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  return photo_->sample(heading, elevation);
}

Bgr Room::floor_colour_at(double x, double y) const {
  return photo_ ? photo_colour(Eigen::Vector3d(x, y, 0.0)) : floor_;
}

Bgr Room::ceiling_colour_at(double x, double y) const {
  return photo_ ? photo_colour(Eigen::Vector3d(x, y, height_)) : ceiling_;
}

double Room::distance_to_wall(const Eigen::Vector2d& from, double heading) const {
  const double c = std::cos(heading), s = std::sin(heading);
  double t = std::numeric_limits<double>::infinity();
  if (c > 0) t = std::min(t, (x_max_ - from.x()) / c);
  if (c < 0) t = std::min(t, (x_min_ - from.x()) / c);
  if (s > 0) t = std::min(t, (y_max_ - from.y()) / s);
  if (s < 0) t = std::min(t, (y_min_ - from.y()) / s);
  return t;
}

double Room::wall_length(int wall) const {
  REORIENT_CHECK(wall >= 0 && wall < 4, "Room::wall_length: wall must be in [0, 3], got ", wall);
  return (wall % 2 == 0) ? y_max_ - y_min_ : x_max_ - x_min_;
}

Eigen::Vector3d Room::wall_to_world(int wall, double s, double z) const {
  REORIENT_CHECK(wall >= 0 && wall < 4, "Room::wall_to_world: wall must be in [0, 3], got ", wall);
  switch (wall) {
    case 0:
      return {x_max_, y_min_ + s, z};
    case 1:
      return {x_max_ - s, y_max_, z};
    case 2:
      return {x_min_, y_max_ - s, z};
    default:
      return {x_min_ + s, y_min_, z};
  }
}

Bgr Room::wall_colour(int wall, double s, double z) const {
  z = std::min(std::max(z, 0.0), height_);
  if (photo_) return photo_colour(wall_to_world(wall & 3, s, z));
  const double light = light_bottom_ + (light_top_ - light_bottom_) * (z / height_);
  Bgr c = base_[static_cast<std::size_t>(wall & 3)];
  bool lit = true;  // windows emit daylight: no indoor lighting gradient on them
  for (int i : by_wall_[static_cast<std::size_t>(wall & 3)]) {
    const WallItem& it = items_[static_cast<std::size_t>(i)];
    if (s < it.s0 || s >= it.s1 || z < it.z0 || z >= it.z1) continue;
    const double u = s - it.s0, v = z - it.z0, w = it.s1 - it.s0, hgt = it.z1 - it.z0;
    switch (it.kind) {
      case WallItemKind::furniture: {
        // A top edge and vertical panel seams every ~0.5 m.
        const bool seam = std::fmod(u, 0.5) < 0.03 || hgt - v < 0.05;
        c = seam ? it.accent : it.colour;
        lit = true;
        break;
      }
      case WallItemKind::door: {
        const bool frame = u < 0.06 || w - u < 0.06 || hgt - v < 0.06;
        const bool handle = std::abs(u - (w - 0.15)) < 0.04 && std::abs(z - 1.0) < 0.03;
        c = (frame || handle) ? it.accent : it.colour;
        lit = true;
        break;
      }
      case WallItemKind::window: {
        // Frame and one mullion each way.
        const bool bar = u < 0.07 || w - u < 0.07 || v < 0.07 || hgt - v < 0.07 || std::abs(u - w / 2) < 0.035 ||
                         std::abs(v - hgt / 2) < 0.035;
        c = bar ? it.accent : it.colour;
        lit = bar;
        break;
      }
      case WallItemKind::poster: {
        const bool stripe = std::abs(v - 0.35 * hgt) < 0.12 * hgt;
        c = stripe ? it.accent : it.colour;
        lit = true;
        break;
      }
      case WallItemKind::spectators: {
        // Columns of people ~0.45 m wide; body cells 0.3 m high; a head on top of each, heights varying.
        const int col = static_cast<int>(std::floor(u / 0.45));
        const std::uint32_t person = hash3(it.pattern, col, 0);
        const double top = hgt - 0.35 * unit(mix(person + 5));
        const double cu = u - (col + 0.5) * 0.45;
        if (v >= top) continue;  // above this person: the wall (or an earlier item) shows
        if (v >= top - 0.22) {
          if (std::abs(cu) > 0.1) continue;
          // Skin and hair tones.
          c = hsv(0.06, 0.35 + 0.3 * unit(mix(person + 9)), 0.3 + 0.55 * unit(mix(person + 13)));
        } else {
          if (std::abs(cu) > 0.21) continue;
          const int row = static_cast<int>(std::floor(v / 0.3));
          c = clothing(hash3(it.pattern, col, row + 1));
        }
        lit = true;
        break;
      }
    }
  }
  return lit ? scale(c, light) : c;
}

}  // namespace reorient::sim
