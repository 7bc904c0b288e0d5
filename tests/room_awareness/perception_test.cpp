// Perception side of room-awareness: pinhole camera and extrinsics, tile projection and exclusions,
// image views, per-tile histograms, blur, perceive().
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <tuple>
#include <type_traits>
#include <vector>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/image_view.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/symmetry/symmetry_group.hpp"
#include "room_awareness/allocation_counter.hpp"
#include "support/generators.hpp"

using namespace reorient;
using reorient::testing::scalar_in;

namespace {

template <class Scalar>
Scalar degrees(Scalar d) {
  return d * pi_v<Scalar> / Scalar(180);
}

/// One YCbCr colour (0…255 as stored) per histogram bin: black, white, then (quadrant, layer) in bin order.
std::array<YCbCr, kColourBins> bin_colours() {
  std::array<YCbCr, kColourBins> c{};
  c[0] = {68, 128, 128};   // centred (−60, 0, 0): low chroma, dark
  c[1] = {200, 128, 128};  // centred (72, 0, 0): low chroma, bright
  for (int q = 0; q < 4; ++q)
    for (int l = 0; l < 3; ++l) {
      const auto y = static_cast<std::uint8_t>(128 + 80 * (l - 1));  // centred −80, 0, 80: layers 0, 1, 2
      const auto cb = static_cast<std::uint8_t>((q & 1) ? 168 : 88), cr = static_cast<std::uint8_t>((q & 2) ? 168 : 88);
      c[std::size_t(2) + std::size_t(3 * q + l)] = {y, cb, cr};
    }
  return c;
}

template <class Scalar>
using Quad = std::array<Eigen::Matrix<Scalar, 2, 1>, 4>;

/// Whether point p lies inside the convex quadrilateral q grown by `grow` pixels: a half-plane test per
/// edge, independent of the scanline fill under test.
template <class Scalar>
bool inside_quad(const Quad<Scalar>& q, double px, double py, double grow = 0) {
  double area = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& a = q[k];
    const auto& b = q[(k + 1) % 4];
    area += double(a.x()) * double(b.y()) - double(b.x()) * double(a.y());
  }
  if (area == 0) return false;  // degenerate: no interior
  const double s = area > 0 ? 1 : -1;
  for (std::size_t k = 0; k < 4; ++k) {
    const double ax = double(q[k].x()), ay = double(q[k].y());
    const double bx = double(q[(k + 1) % 4].x()), by = double(q[(k + 1) % 4].y());
    const double len = std::hypot(bx - ax, by - ay);
    if (len == 0) continue;  // a repeated corner adds no edge
    const double cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    if (s * cross / len < -grow) return false;
  }
  return true;
}

/// An owned YCbCr 4:4:4 test image with optional row padding.
class Image444 {
 public:
  Image444(int width, int height, int padding = 0)
      : width_(width), height_(height), stride_(3 * width + padding), data_(std::size_t(stride_) * height, 0) {}

  void fill(YCbCr c) {
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) set(x, y, c);
  }
  /// Paints the pixels whose centres lie in `q` grown by `grow` pixels.
  template <class Scalar>
  void paint(const Quad<Scalar>& q, YCbCr c, double grow = 0) {
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x)
        if (inside_quad(q, x + 0.5, y + 0.5, grow)) set(x, y, c);
  }
  void set(int x, int y, YCbCr c) {
    std::uint8_t* p = &data_[std::size_t(y) * std::size_t(stride_) + 3 * std::size_t(x)];
    p[0] = c.y, p[1] = c.cb, p[2] = c.cr;
  }
  YCbCr get(int x, int y) const {
    const std::uint8_t* p = &data_[std::size_t(y) * std::size_t(stride_) + 3 * std::size_t(x)];
    return {p[0], p[1], p[2]};
  }
  ImageView view() const { return ImageView(data_.data(), width_, height_, stride_, PixelFormat::ycbcr444); }

  /// The same scene in YUYV: Y per pixel, each pair's chroma averaged (what a 4:2:2 sensor reports).
  std::vector<std::uint8_t> yuyv() const {
    std::vector<std::uint8_t> out(std::size_t(width_) * std::size_t(height_) * 2);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; x += 2) {
        const YCbCr a = get(x, y), b = get(x + 1, y);
        std::uint8_t* o = &out[(std::size_t(y) * std::size_t(width_) + std::size_t(x)) * 2];
        o[0] = a.y, o[1] = std::uint8_t((a.cb + b.cb + 1) / 2), o[2] = b.y, o[3] = std::uint8_t((a.cr + b.cr + 1) / 2);
      }
    return out;
  }

 private:
  int width_, height_, stride_;
  std::vector<std::uint8_t> data_;
};

template <class Scalar>
ColourHistogram<Scalar> unit_bin(int b) {
  ColourHistogram<Scalar> h = ColourHistogram<Scalar>::Zero();
  h[b] = 1;
  return h;
}

template <class Scalar>
const ProjectedTile<Scalar>* find_tile(const TileProjection<Scalar>& p, int tile) {
  for (const auto& t : p.visible)
    if (t.tile == tile) return &t;
  for (const auto& t : p.excluded)
    if (t.tile == tile) return &t;
  return nullptr;
}

template <class Scalar>
TileExclusion reason_of(const TileProjection<Scalar>& p, int tile) {
  const auto* t = find_tile(p, tile);
  REQUIRE(t != nullptr);
  return t->exclusion;
}

/// The perceived histogram of `tile` and its sample count, or nullptr when the tile was not perceived.
template <class Scalar>
struct Perceived {
  const ColourHistogram<Scalar>* histogram;
  int samples;
};
template <class Scalar>
std::optional<Perceived<Scalar>> find_perceived(const Perception<Scalar>& p, int tile) {
  REQUIRE(p.tiles.size() == p.samples.size());
  for (std::size_t i = 0; i < p.tiles.size(); ++i)
    if (p.tiles[i].first == tile) return Perceived<Scalar>{&p.tiles[i].second, p.samples[i]};
  return std::nullopt;
}

/// The thesis' cylinder (r = 4 m, 2 × 26 tiles) seen by a NAO v4 top camera, head level.
template <class Scalar>
struct NaoScene {
  Cylinder<Scalar> cylinder{};
  PinholeCamera<Scalar> camera = PinholeCamera<Scalar>::nao_v4();
  CameraExtrinsics<Scalar> extrinsics = CameraExtrinsics<Scalar>::nao_top_camera();
};

/// Each visible tile of `proj` painted as a textured patch: pixels spread over the Y, Cb, Cr thresholds
/// about a colour of its own.
void paint_textured_tiles(Image444& img, const TileProjection<double>& proj, std::mt19937& rng) {
  const auto clamp8 = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
  for (const auto& t : proj.visible) {
    std::normal_distribution<double> y(std::uniform_real_distribution<double>(70, 180)(rng), 30);
    std::normal_distribution<double> cb(128 + std::uniform_real_distribution<double>(-30, 30)(rng), 15);
    std::normal_distribution<double> cr(128 + std::uniform_real_distribution<double>(-30, 30)(rng), 15);
    for (int py = 0; py < 480; ++py)
      for (int px = 0; px < 640; ++px)
        if (inside_quad(t.corners, px + 0.5, py + 0.5)) img.set(px, py, {clamp8(y(rng)), clamp8(cb(rng)), clamp8(cr(rng))});
  }
}

/// `in` relit: linear light times k (Y and the chroma offsets scale), chroma shifted by dcb, dcr levels.
Image444 relit(const Image444& in, double k, double dcb, double dcr) {
  const auto clamp8 = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
  Image444 out(640, 480);
  for (int py = 0; py < 480; ++py)
    for (int px = 0; px < 640; ++px) {
      const YCbCr c = in.get(px, py);
      out.set(px, py, {clamp8(k * c.y), clamp8(128 + k * (c.cb - 128) + dcb), clamp8(128 + k * (c.cr - 128) + dcr)});
    }
  return out;
}

/// The mean SSD between the tile histograms perceived in two 640 × 480 frames of the same view.
double mean_tile_ssd(const NaoScene<double>& s, const Pose2<double>& pose, const Image444& a_img, const Image444& b_img,
                     const PerceptionParams<double>& p) {
  Perception<double> a, b;
  perceive(a_img.view(), s.cylinder, pose, s.extrinsics, s.camera, p, a);
  perceive(b_img.view(), s.cylinder, pose, s.extrinsics, s.camera, p, b);
  REQUIRE(a.tiles.size() == b.tiles.size());
  double sum = 0;
  for (std::size_t i = 0; i < a.tiles.size(); ++i) sum += (a.tiles[i].second - b.tiles[i].second).squaredNorm();
  return sum / double(a.tiles.size());
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Camera

TEMPLATE_TEST_CASE("A point straight ahead projects to the principal point", "[room_awareness][camera]", float,
                   double) {
  using Scalar = TestType;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const auto cam = PinholeCamera<Scalar>::nao_v4();
  for (Scalar z : {Scalar(0.1), Scalar(1), Scalar(40)}) {
    const auto uv = cam.project(Vector3(0, 0, z));
    REQUIRE(uv);
    CHECK(uv->x() == Approx(320));
    CHECK(uv->y() == Approx(240));
  }
  CHECK(cam.ox() == Scalar(320));
  CHECK(cam.oy() == Scalar(240));
}

TEMPLATE_TEST_CASE("Projection matches a hand-computed value and rejects points behind the camera",
                   "[room_awareness][camera]", float, double) {
  using Scalar = TestType;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const PinholeCamera<Scalar> cam(500, 400, 320, 240, 640, 480);
  // u = 500 · 1/2 + 320 = 570, v = 400 · (−0.5)/2 + 240 = 140: right of and above the centre.
  const auto uv = cam.project(Vector3(1, -0.5, 2));
  REQUIRE(uv);
  CHECK(uv->x() == Approx(570));
  CHECK(uv->y() == Approx(140));
  // The ray through the image point leads back to the camera-frame point.
  const Vector3 r = cam.ray(*uv) * Scalar(2);
  CHECK(r.x() == Approx(1));
  CHECK(r.y() == Approx(-0.5));
  CHECK_FALSE(cam.project(Vector3(1, 1, 0)));
  CHECK_FALSE(cam.project(Vector3(0, 0, -1)));
  CHECK(cam.contains(Vector2(0, 480)));
  CHECK_FALSE(cam.contains(Vector2(0, 480), 1));
  CHECK_FALSE(cam.contains(Vector2(640.5, 10)));
}

TEMPLATE_TEST_CASE("The NAO field-of-view factories give the right focal lengths", "[room_awareness][camera]", float,
                   double) {
  using Scalar = TestType;
  // fx = 320 / tan(60.97°/2), fy = 240 / tan(47.64°/2); square pixels to 0.01 %.
  const auto v4 = PinholeCamera<Scalar>::nao_v4();
  CHECK(v4.width() == 640);
  CHECK(v4.height() == 480);
  CHECK(v4.fx() == Approx(543.5776).epsilon(1e-5));
  CHECK(v4.fy() == Approx(543.6388).epsilon(1e-5));
  const auto v33 = PinholeCamera<Scalar>::nao_v3_3();
  CHECK(v33.fx() == Approx(722.1210).epsilon(1e-5));
  CHECK(v33.fy() == Approx(721.4666).epsilon(1e-5));
  // Half resolution halves the focal length, the field of view stays.
  CHECK(PinholeCamera<Scalar>::nao_v4(320, 240).fx() == Approx(543.5776 / 2).epsilon(1e-5));
  const auto k = v4.matrix();
  CHECK(k(0, 0) == v4.fx());
  CHECK(k(1, 2) == v4.oy());
}

TEMPLATE_TEST_CASE("The NAO top camera sits 0.5 m high and 5.9 cm forward and looks 1.2 degrees down",
                   "[room_awareness][camera]", float, double) {
  using Scalar = TestType;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const auto ext = CameraExtrinsics<Scalar>::nao_top_camera();
  const Vector3 c = ext.center_in_robot();
  CHECK(c.x() == Approx(0.05871).margin(1e-6));
  CHECK(c.y() == Approx(0).margin(1e-6));
  CHECK(c.z() == Approx(0.5).margin(1e-5));
  // A point at the camera's height straight ahead is 1.2° above the optical axis: v = oy − fy·tan 1.2°.
  const auto cam = PinholeCamera<Scalar>::nao_v4();
  const auto uv = cam.project(ext.world_to_camera(Pose2<Scalar>()) * Vector3(10, 0, c.z()));
  REQUIRE(uv);
  CHECK(uv->x() == Approx(320).margin(1e-3));
  CHECK(uv->y() == Approx(228.6124).margin(1e-2));
}

TEMPLATE_TEST_CASE("World to camera follows eq. 3.9 for a 2-D pose and a pan-tilt head", "[room_awareness][camera]",
                   float, double) {
  using Scalar = TestType;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const Scalar tol = std::is_same<Scalar, float>::value ? Scalar(1e-5) : Scalar(1e-12);
  const Pose2<Scalar> robot(1, 2, pi_v<Scalar> / 2);  // at (1, 2), facing world +y
  SECTION("level head: ahead is +z, the robot's right (world +x) is camera +x, up is camera −y") {
    const auto ext = CameraExtrinsics<Scalar>::from_head(Scalar(0.4), 0, 0, 0, 0);
    const auto m = ext.world_to_camera(robot);
    CHECK((m * Vector3(1, 5, Scalar(0.4)) - Vector3(0, 0, 3)).norm() <= tol);
    CHECK((m * Vector3(2, 5, Scalar(0.4)) - Vector3(1, 0, 3)).norm() <= tol);
    CHECK((m * Vector3(1, 5, Scalar(1.4)) - Vector3(0, -1, 3)).norm() <= tol);
    CHECK((ext.center_in_world(robot) - Vector3(1, 2, Scalar(0.4))).norm() <= tol);
  }
  SECTION("head yaw +90 degrees looks to the robot's left") {
    const auto ext = CameraExtrinsics<Scalar>::from_head(Scalar(0.4), 0, 0, pi_v<Scalar> / 2, 0);
    CHECK((ext.world_to_camera(robot) * Vector3(-2, 2, Scalar(0.4)) - Vector3(0, 0, 3)).norm() <= tol);
  }
  SECTION("positive head pitch looks down") {
    const Scalar pitch = Scalar(0.3);
    const auto ext = CameraExtrinsics<Scalar>::from_head(Scalar(0.4), 0, 0, 0, pitch);
    const Vector3 p = ext.world_to_camera(Pose2<Scalar>()) * Vector3(3, 0, Scalar(0.4) - 3 * std::tan(pitch));
    CHECK(p.x() == Approx(0).margin(tol));
    CHECK(p.y() == Approx(0).margin(tol));
    CHECK(p.z() == Approx(3 / std::cos(pitch)));
  }
  SECTION("the camera offset turns with the head") {
    const auto ext = CameraExtrinsics<Scalar>::from_head(Scalar(0.4), Scalar(0.1), Scalar(0.05), pi_v<Scalar> / 2, 0);
    CHECK((ext.center_in_robot() - Vector3(0, Scalar(0.1), Scalar(0.45))).norm() <= tol);
  }
}

TEMPLATE_TEST_CASE("CameraExtrinsics agrees with the view filter's camera_view", "[room_awareness][camera][property]",
                   float, double) {
  using Scalar = TestType;
  const Scalar tol = std::is_same<Scalar, float>::value ? Scalar(1e-4) : Scalar(1e-10);
  rc::prop("same optical centre, axis heading and elevation for any pose and head joints", [tol] {
    const auto pose = *reorient::testing::pose_in<Scalar>(5);
    const Scalar yaw = *scalar_in<Scalar>(-2, 2), pitch = *scalar_in<Scalar>(Scalar(-0.6), Scalar(0.6));
    const auto ext = CameraExtrinsics<Scalar>::nao_top_camera(yaw, pitch);
    const CameraView<Scalar> theirs = camera_view(pose, yaw, pitch);
    const CameraView<Scalar> ours = camera_view_from_axis(ext.center_in_world(pose), ext.optical_axis_in_world(pose));
    RC_ASSERT((ours.center - theirs.center).norm() <= tol);
    RC_ASSERT(std::abs(angle_diff(ours.yaw, theirs.yaw)) <= tol);
    RC_ASSERT(std::abs(ours.elevation - theirs.elevation) <= tol);
  });
}

TEST_CASE("Camera and extrinsics reject bad values naming them", "[room_awareness][camera]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(PinholeCamerad(0, 500, 320, 240, 640, 480), Catch::Contains("fx"));
  CHECK_THROWS_WITH(PinholeCamerad(500, nan, 320, 240, 640, 480), Catch::Contains("fy"));
  CHECK_THROWS_WITH(PinholeCamerad(500, 500, 320, 240, 0, 480), Catch::Contains("image size"));
  CHECK_THROWS_WITH(PinholeCamerad::from_fov(640, 480, 4.0, 0.8), Catch::Contains("hfov"));
  CHECK_THROWS_WITH(CameraExtrinsicsd::from_head(0.4, 0, 0, nan, 0), Catch::Contains("head_yaw"));
  CHECK_THROWS_WITH(CameraExtrinsicsd::from_head(0.4, 0, 0, 0, nan), Catch::Contains("head_pitch"));
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2;
  CHECK_THROWS_WITH(CameraExtrinsicsd(scaled), Catch::Contains("orthonormal"));
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = nan;
  CHECK_THROWS_AS(CameraExtrinsicsd(bad), InvalidArgument);
}

// ---------------------------------------------------------------------------------------------------------
// Tile projection

TEMPLATE_TEST_CASE("From the centre the tiles ahead are visible and every tile is sorted once",
                   "[room_awareness][tiles]", float, double) {
  using Scalar = TestType;
  const NaoScene<Scalar> s;
  TileProjection<Scalar> out;
  project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, TileProjectionParams<Scalar>{}, out);
  std::vector<int> visible;
  for (const auto& t : out.visible) visible.push_back(t.tile);
  // Columns 0, 1 (0…27.7°) and 24, 25 (−27.7…0°) of both rows lie inside the ±30.5° field of view.
  CHECK(visible == std::vector<int>{0, 1, 24, 25, 26, 27, 50, 51});
  CHECK(out.visible.size() + out.excluded.size() == 52u);
  std::vector<bool> seen(52, false);
  for (const auto* list : {&out.visible, &out.excluded})
    for (const auto& t : *list) {
      CHECK_FALSE(seen[std::size_t(t.tile)]);
      seen[std::size_t(t.tile)] = true;
    }
  for (const auto& t : out.visible) {
    CHECK(t.exclusion == TileExclusion::none);
    CHECK(t.has_corners);
    for (const auto& c : t.corners) CHECK(s.camera.contains(c));
    CHECK(t.distance == Approx(4).margin(0.1));
  }
  // Corner order: (a0, z0), (a1, z0), (a1, z1), (a0, z1); a1 > a0 is further left, z1 higher.
  const auto* t0 = find_tile(out, 0);
  CHECK(t0->corners[1].x() < t0->corners[0].x());
  CHECK(t0->corners[3].y() < t0->corners[0].y());
}

TEMPLATE_TEST_CASE("Each exclusion reason comes from a constructed pose", "[room_awareness][tiles]", float, double) {
  using Scalar = TestType;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const NaoScene<Scalar> s;
  const TileProjectionParams<Scalar> params{};
  TileProjection<Scalar> out;
  SECTION("behind the camera: the wall behind a robot on the centre") {
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, out);
    CHECK(reason_of(out, 13) == TileExclusion::behind_camera);
    CHECK_FALSE(find_tile(out, 13)->has_corners);
    CHECK(reason_of(out, 6) == TileExclusion::behind_camera);  // 83…97°: straddles the camera plane
  }
  SECTION("out of view and partly outside the image: columns beside the field of view") {
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, out);
    CHECK(reason_of(out, 2) == TileExclusion::partly_outside_image);  // 27.7…41.5°, the edge at 30.5°
    CHECK(reason_of(out, 23) == TileExclusion::partly_outside_image);
    CHECK(reason_of(out, 3) == TileExclusion::out_of_view);  // 41.5…55.4°, in front but beside the image
  }
  SECTION("a margin turns visible tiles near the border into partly outside") {
    TileProjectionParams<Scalar> wide = params;
    wide.image_margin = 200;
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, wide, out);
    CHECK(reason_of(out, 1) == TileExclusion::partly_outside_image);
  }
  SECTION("too close: 0.8 m from the wall") {
    project_tiles(s.cylinder, Pose2<Scalar>(Scalar(3.2), 0, 0), s.extrinsics, s.camera, params, out);
    CHECK(reason_of(out, 0) == TileExclusion::too_close);
    CHECK(reason_of(out, 25) == TileExclusion::too_close);
    CHECK(find_tile(out, 0)->distance < params.min_distance);
  }
  SECTION("too steep: looking along the wall") {
    project_tiles(s.cylinder, Pose2<Scalar>(0, Scalar(3.5), 0), s.extrinsics, s.camera, params, out);
    CHECK(reason_of(out, 4) == TileExclusion::too_steep);
    CHECK(find_tile(out, 4)->incidence > params.max_incidence);
    CHECK(find_tile(out, 4)->distance > params.min_distance);
    CHECK(reason_of(out, 3) == TileExclusion::none);  // 59.6°, just below the limit
  }
  SECTION("occluded: a robot 1 m ahead") {
    const std::vector<ObstacleDisc<Scalar>> tall{{Vector2(1, 0), Scalar(0.2)}};
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, tall, out);
    for (int t : {0, 25, 26, 51}) CHECK(reason_of(out, t) == TileExclusion::occluded);
    for (int t : {1, 24, 27, 50}) CHECK(reason_of(out, t) == TileExclusion::none);  // beyond its ±12°
    // A NAO-sized obstacle (0.55 m) hides the lower row only; a 10 cm one nothing.
    const std::vector<ObstacleDisc<Scalar>> nao{{Vector2(1, 0), Scalar(0.2), Scalar(0.55)}};
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, nao, out);
    for (int t : {0, 25}) CHECK(reason_of(out, t) == TileExclusion::occluded);
    for (int t : {26, 51}) CHECK(reason_of(out, t) == TileExclusion::none);
    const std::vector<ObstacleDisc<Scalar>> low{{Vector2(1, 0), Scalar(0.2), Scalar(0.1)}};
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, low, out);
    CHECK(out.visible.size() == 8u);
    // Obstacles are in the robot frame: they turn with the robot.
    project_tiles(s.cylinder, Pose2<Scalar>(0, 0, pi_v<Scalar>), s.extrinsics, s.camera, params, tall, out);
    CHECK(reason_of(out, 12) == TileExclusion::occluded);
    CHECK(reason_of(out, 0) == TileExclusion::behind_camera);
    // An obstacle beyond the wall hides nothing.
    const std::vector<ObstacleDisc<Scalar>> outside{{Vector2(6, 0), Scalar(0.5)}};
    project_tiles(s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, outside, out);
    CHECK(out.visible.size() == 8u);
  }
}

TEMPLATE_TEST_CASE("Projection is equivariant under the map's rotation group", "[room_awareness][tiles][property]",
                   float, double) {
  using Scalar = TestType;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  const bool is_float = std::is_same<Scalar, float>::value;
  const Scalar corner_tol = is_float ? Scalar(0.05) : Scalar(1e-6);  // px
  const Scalar border_tol = is_float ? Scalar(1e-3) : Scalar(1e-8);  // m, rad, px/fx: decisions this close may flip
  rc::prop("g_m P sees tile rotate_tile(t, m, n) where P sees tile t, at the same image quadrilateral", [=] {
    const int n = *rc::gen::element(1, 2, 3, 4, 6);
    CylinderParams<Scalar> cp;
    cp.columns = n * *rc::gen::inRange(std::max(1, (3 + n - 1) / n), 60 / n + 1);
    cp.rows = *rc::gen::inRange(1, 4);
    cp.radius = *scalar_in<Scalar>(3, 6);
    cp.z_min = *scalar_in<Scalar>(Scalar(0.1), Scalar(0.6));
    cp.z_max = cp.z_min + *scalar_in<Scalar>(Scalar(0.4), Scalar(1.5));
    cp.first_column_angle = *scalar_in<Scalar>(-pi_v<Scalar>, pi_v<Scalar>);
    cp.center = Vector2(*scalar_in<Scalar>(-2, 2), *scalar_in<Scalar>(-2, 2));
    const Cylinder<Scalar> cyl(cp);
    const SymmetryGroup<Scalar> group(n, cp.center);
    const int m = *rc::gen::inRange(0, n);
    const Scalar rho = *scalar_in<Scalar>(0, Scalar(0.9)) * (cp.radius - Scalar(0.2));
    const Scalar phi = *scalar_in<Scalar>(-pi_v<Scalar>, pi_v<Scalar>);
    const Pose2<Scalar> pose(cp.center + rho * Vector2(std::cos(phi), std::sin(phi)),
                             *scalar_in<Scalar>(-pi_v<Scalar>, pi_v<Scalar>));
    const auto ext = CameraExtrinsics<Scalar>::nao_top_camera(*scalar_in<Scalar>(-1, 1),
                                                              *scalar_in<Scalar>(Scalar(-0.15), Scalar(0.3)));
    const auto cam = PinholeCamera<Scalar>::nao_v4();
    const TileProjectionParams<Scalar> params{};
    // Robot-frame obstacles move with the robot, so the same list applies to both poses.
    const std::vector<ObstacleDisc<Scalar>> obstacles{{Vector2(Scalar(1.2), Scalar(0.3)), Scalar(0.15), Scalar(0.6)}};

    TileProjection<Scalar> a, b;
    project_tiles(cyl, pose, ext, cam, params, obstacles, a);
    const Pose2<Scalar> moved = group.apply(m, pose);
    project_tiles(cyl, moved, ext, cam, params, obstacles, b);
    RC_ASSERT(b.visible.size() + b.excluded.size() == std::size_t(cyl.tiles()));

    const auto w2c = ext.world_to_camera(pose);
    // How close tile t of the first projection is to one of the decisions, in metres, radians or px/fx.
    const auto margin = [&](const ProjectedTile<Scalar>& t) {
      using std::abs;
      Scalar d = std::min(abs(t.distance - params.min_distance), abs(t.incidence - params.max_incidence));
      for (const auto& c : cyl.tile_corners(t.tile)) d = std::min(d, abs((w2c * c).z()));
      if (t.has_corners)
        for (const auto& c : t.corners)
          d = std::min({d, abs(c.x()) / cam.fx(), abs(c.x() - Scalar(cam.width())) / cam.fx(), abs(c.y()) / cam.fy(),
                        abs(c.y() - Scalar(cam.height())) / cam.fy()});
      return d;
    };
    for (const auto* list : {&a.visible, &a.excluded})
      for (const auto& t : *list) {
        const auto* u = find_tile(b, cyl.rotate_tile(t.tile, m, n));
        RC_ASSERT(u != nullptr);
        if (t.exclusion != u->exclusion) {
          // Only a tile sitting on a decision boundary may change its verdict through rounding.
          RC_ASSERT(margin(t) < border_tol);
          continue;
        }
        if (t.exclusion != TileExclusion::none) continue;
        for (std::size_t k = 0; k < 4; ++k) RC_ASSERT((t.corners[k] - u->corners[k]).norm() <= corner_tol);
      }
  });
}

TEST_CASE("Tile projection rejects bad parameters and obstacles naming them", "[room_awareness][tiles]") {
  const NaoScene<double> s;
  TileProjection<double> out;
  TileProjectionParams<double> p;
  p.min_distance = -1;
  CHECK_THROWS_WITH(project_tiles(s.cylinder, Pose2d(), s.extrinsics, s.camera, p, out),
                    Catch::Contains("min_distance"));
  p = {};
  p.max_incidence = 0;
  CHECK_THROWS_WITH(project_tiles(s.cylinder, Pose2d(), s.extrinsics, s.camera, p, out),
                    Catch::Contains("max_incidence"));
  const std::vector<ObstacleDisc<double>> bad{{Eigen::Vector2d(1, 0), 0.2}, {Eigen::Vector2d(1, 0), -0.2}};
  CHECK_THROWS_WITH(project_tiles(s.cylinder, Pose2d(), s.extrinsics, s.camera, {}, bad, out),
                    Catch::Contains("obstacle 1 radius"));
  const std::vector<ObstacleDisc<double>> nan_height{
      {Eigen::Vector2d(1, 0), 0.2, std::numeric_limits<double>::quiet_NaN()}};
  CHECK_THROWS_WITH(project_tiles(s.cylinder, Pose2d(), s.extrinsics, s.camera, {}, nan_height, out),
                    Catch::Contains("obstacle 0 height"));
}

// ---------------------------------------------------------------------------------------------------------
// Image views

TEST_CASE("ImageView reads Y Cb Cr from both layouts with padded rows", "[room_awareness][image]") {
  // 4 × 2 pixels, 2 bytes of row padding.
  const std::vector<std::uint8_t> ycc{10, 11, 12, 20, 21, 22, 30, 31, 32, 40, 41, 42, 0, 0,
                                      50, 51, 52, 60, 61, 62, 70, 71, 72, 80, 81, 82, 0, 0};
  const ImageView a(ycc.data(), 4, 2, 14, PixelFormat::ycbcr444);
  CHECK(a.at(3, 1).y == 80);
  CHECK(a.at(3, 1).cb == 81);
  CHECK(a.at(3, 1).cr == 82);
  CHECK(a.pixel(1, 0).y == 20);
  const std::vector<std::uint8_t> yuyv{1, 100, 2, 200, 3, 101, 4, 201, 9, 9, 5, 102, 6, 202, 7, 103, 8, 203, 9, 9};
  const ImageView b(yuyv.data(), 4, 2, 10, PixelFormat::yuyv);
  CHECK(b.at(2, 0).y == 3);
  CHECK(b.at(3, 0).y == 4);
  CHECK(b.at(3, 0).cb == 101);
  CHECK(b.at(3, 0).cr == 201);
  CHECK(b.at(1, 1).y == 6);
  CHECK(b.at(0, 1).cr == 202);
  CHECK_THROWS_WITH(b.at(4, 0), Catch::Contains("outside"));
}

TEST_CASE("ImageView rejects bad buffers naming the problem", "[room_awareness][image]") {
  const std::vector<std::uint8_t> buf(std::size_t(64) * 3 * 8);
  CHECK_THROWS_WITH(ImageView(nullptr, 64, 8, 192, PixelFormat::ycbcr444), Catch::Contains("null"));
  CHECK_THROWS_WITH(ImageView(buf.data(), 0, 8, 192, PixelFormat::ycbcr444), Catch::Contains("width and height"));
  CHECK_THROWS_WITH(ImageView(buf.data(), 64, -1, 192, PixelFormat::ycbcr444), Catch::Contains("width and height"));
  CHECK_THROWS_WITH(ImageView(buf.data(), 64, 8, 191, PixelFormat::ycbcr444), Catch::Contains("stride 191"));
  CHECK_THROWS_WITH(ImageView(buf.data(), 64, 8, 127, PixelFormat::yuyv), Catch::Contains("stride 127"));
  CHECK_THROWS_WITH(ImageView(buf.data(), 63, 8, 192, PixelFormat::yuyv), Catch::Contains("even width"));
  CHECK_NOTHROW(ImageView(buf.data(), 64, 8, 128, PixelFormat::yuyv));
}

// ---------------------------------------------------------------------------------------------------------
// Histograms

TEST_CASE("The bin colours of the tests cover every bin", "[room_awareness][histogram]") {
  const auto colours = bin_colours();
  for (int b = 0; b < kColourBins; ++b) {
    const YCbCr c = colours[std::size_t(b)];
    CHECK(colour_bin(c.y - 128, c.cb - 128, c.cr - 128) == b);
  }
}

TEMPLATE_TEST_CASE("A tile filled with one colour has histogram 1 in that colour's bin", "[room_awareness][histogram]",
                   float, double) {
  using Scalar = TestType;
  const NaoScene<Scalar> s;
  const Pose2<Scalar> pose(Scalar(0.3), Scalar(-0.2), Scalar(0.05));
  Perception<Scalar> out;
  Image444 img(640, 480);
  const auto colours = bin_colours();
  const PerceptionParams<Scalar> params{};
  perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, params, out);
  REQUIRE(find_tile(out.projection, 1)->exclusion == TileExclusion::none);
  const Quad<Scalar> quad = find_tile(out.projection, 1)->corners;
  for (int b = 0; b < kColourBins; ++b) {
    CAPTURE(b);
    const int background = (b + 7) % kColourBins;
    img.fill(colours[std::size_t(background)]);
    // Grown by 1.5 px so that the painter's and the fill's rounding at the edges cannot disagree.
    img.paint(quad, colours[std::size_t(b)], 1.5);
    perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, params, out);
    const auto t = find_perceived(out, 1);
    REQUIRE(t);
    CHECK(t->samples > 1000);
    CHECK(*t->histogram == unit_bin<Scalar>(b));
    // A tile that shares no edge or corner with it sees only the background.
    const auto far = find_perceived(out, 51);
    REQUIRE(far);
    CHECK(*far->histogram == unit_bin<Scalar>(background));
  }
}

TEST_CASE("The scanline fill counts exactly the pixel centres inside the quadrilateral",
          "[room_awareness][histogram][property]") {
  rc::prop("convex quadrilaterals, also reaching out of the image, any step", [] {
    const int w = 2 * *rc::gen::inRange(4, 40), h = *rc::gen::inRange(8, 60);
    const double cx = *scalar_in<double>(-10, w + 10), cy = *scalar_in<double>(-10, h + 10);
    const double rx = *scalar_in<double>(0.3, 40), ry = *scalar_in<double>(0.3, 40);
    // Four points on an ellipse in angular order form a convex quadrilateral.
    std::array<double, 4> a;
    for (auto& x : a) x = *scalar_in<double>(0, 2 * pi_v<double>);
    std::sort(a.begin(), a.end());
    if (*rc::gen::arbitrary<bool>()) std::reverse(a.begin(), a.end());
    Quad<double> q;
    for (std::size_t k = 0; k < 4; ++k) q[k] = Eigen::Vector2d(cx + rx * std::cos(a[k]), cy + ry * std::sin(a[k]));
    HistogramParams<double> hp;
    hp.step = *rc::gen::inRange(1, 5);
    Image444 img(w, h);
    img.fill({128, 128, 128});
    ColourHistogram<double> hist;
    const int counted = tile_histogram(img.view(), q, hp, hist);
    int expected = 0;
    for (int y = 0; y < h; y += hp.step)
      for (int x = 0; x < w; x += hp.step) expected += inside_quad(q, x + 0.5, y + 0.5) ? 1 : 0;
    RC_ASSERT(counted == expected);
    if (counted > 0)
      RC_ASSERT(std::abs(hist.sum() - 1) < 1e-12);
    else
      RC_ASSERT(hist.isZero());
  });
}

TEMPLATE_TEST_CASE("YUYV and YCbCr 4:4:4 images of the same scene give the same histograms",
                   "[room_awareness][histogram]", float, double) {
  using Scalar = TestType;
  const NaoScene<Scalar> s;
  const Pose2<Scalar> pose(Scalar(-0.4), Scalar(0.6), Scalar(-0.1));
  const auto colours = bin_colours();
  Perception<Scalar> a, b;
  Image444 img(640, 480, /*padding=*/6);
  img.fill(colours[9]);
  project_tiles(s.cylinder, pose, s.extrinsics, s.camera, TileProjectionParams<Scalar>{}, a.projection);
  REQUIRE(a.projection.visible.size() >= 6u);
  for (const auto& t : a.projection.visible) img.paint(t.corners, colours[std::size_t(t.tile % kColourBins)]);
  const auto yuyv = img.yuyv();
  const ImageView v422(yuyv.data(), 640, 480, 1280, PixelFormat::yuyv);
  for (int step : {1, 2, 3}) {
    CAPTURE(step);
    PerceptionParams<Scalar> params;
    params.histogram.step = step;
    perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, params, a);
    perceive(v422, s.cylinder, pose, s.extrinsics, s.camera, params, b);
    REQUIRE(a.tiles.size() == b.tiles.size());
    for (std::size_t i = 0; i < a.tiles.size(); ++i) {
      const int tile = a.tiles[i].first;
      CAPTURE(tile);
      REQUIRE(tile == b.tiles[i].first);
      REQUIRE(a.samples[i] == b.samples[i]);
      const auto& quad = find_tile(a.projection, tile)->corners;
      Scalar top = quad[0].y(), bottom = top;
      for (const auto& c : quad) top = std::min(top, c.y()), bottom = std::max(bottom, c.y());
      // Only pixels whose pair partner lies across the tile's left or right edge can differ: ≤ 2 per row.
      const Scalar rows = (bottom - top) / Scalar(step) + 2;
      const Scalar bound = 2 * rows / Scalar(a.samples[i]);
      const Scalar l1 = (a.tiles[i].second - b.tiles[i].second).cwiseAbs().sum();
      CHECK(l1 <= 2 * bound);
      CHECK(a.tiles[i].second[tile % kColourBins] > Scalar(0.95));
    }
  }
}

TEMPLATE_TEST_CASE("Subsampling keeps a uniform tile's histogram", "[room_awareness][histogram]", float, double) {
  using Scalar = TestType;
  const NaoScene<Scalar> s;
  const Pose2<Scalar> pose;
  const auto colours = bin_colours();
  Image444 img(640, 480);
  img.fill(colours[0]);
  Perception<Scalar> out;
  PerceptionParams<Scalar> params;
  perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, params, out);
  img.paint(find_tile(out.projection, 25)->corners, colours[10], 1.5);
  perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, params, out);
  const int full = find_perceived(out, 25)->samples;
  for (int step : {2, 3, 4, 7}) {
    CAPTURE(step);
    params.histogram.step = step;
    perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, params, out);
    const auto t = find_perceived(out, 25);
    REQUIRE(t);
    CHECK(*t->histogram == unit_bin<Scalar>(10));
    CHECK(double(t->samples) * step * step == Approx(full).epsilon(0.15));
  }
}

TEST_CASE("Blur neighbours are the adjacent layers and chroma quadrants", "[room_awareness][histogram]") {
  using N = std::array<int, 4>;
  CHECK(colour_bin_neighbours(0) == N{2, 5, 8, 11});    // black: the darkest layer of each quadrant
  CHECK(colour_bin_neighbours(1) == N{4, 7, 10, 13});   // white: the brightest layer of each quadrant
  CHECK(colour_bin_neighbours(2) == N{0, 3, 5, 8});     // q0 layer 0: black, q0 layer 1, q1 and q2 layer 0
  CHECK(colour_bin_neighbours(6) == N{5, 7, 3, 12});    // q1 layer 1: layers 0 and 2, q0 and q3 layer 1
  CHECK(colour_bin_neighbours(13) == N{12, 1, 10, 7});  // q3 layer 2: layer 1, white, q2 and q1 layer 2
  for (int b = 0; b < kColourBins; ++b) {
    CAPTURE(b);
    const N n = colour_bin_neighbours(b);
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(n[i] != b);
      for (std::size_t j = i + 1; j < 4; ++j) CHECK(n[i] != n[j]);
      const N back = colour_bin_neighbours(n[i]);
      CHECK(std::count(back.begin(), back.end(), b) == 1);  // symmetric
    }
  }
  CHECK_THROWS_WITH(colour_bin_neighbours(14), Catch::Contains("bin 14"));
}

TEMPLATE_TEST_CASE("Blur conserves mass and spreads to the documented neighbours", "[room_awareness][histogram]", float,
                   double) {
  using Scalar = TestType;
  const Scalar tol = std::is_same<Scalar, float>::value ? Scalar(1e-6) : Scalar(1e-14);
  const ColourHistogram<Scalar> h = blur_histogram(unit_bin<Scalar>(6), Scalar(0.4));
  ColourHistogram<Scalar> expected = ColourHistogram<Scalar>::Zero();
  expected[6] = Scalar(0.6);
  for (int n : {5, 7, 3, 12}) expected[n] = Scalar(0.1);
  CHECK((h - expected).cwiseAbs().maxCoeff() <= tol);
  CHECK((blur_histogram(unit_bin<Scalar>(3), Scalar(0)) - unit_bin<Scalar>(3)).isZero());
  rc::prop("any normalised histogram keeps sum 1 and stays non-negative", [tol] {
    ColourHistogram<Scalar> x;
    for (int b = 0; b < kColourBins; ++b) x[b] = *scalar_in<Scalar>(0, 1);
    if (x.sum() <= 0) x[0] = 1;
    x /= x.sum();
    const ColourHistogram<Scalar> y = blur_histogram(x, *scalar_in<Scalar>(0, 1));
    RC_ASSERT(std::abs(y.sum() - Scalar(1)) <= 10 * tol);
    RC_ASSERT(y.minCoeff() >= Scalar(0));
  });
  // Through perceive: a uniform tile gives the blurred unit histogram.
  const NaoScene<Scalar> s;
  Image444 img(640, 480);
  img.fill(bin_colours()[0]);
  PerceptionParams<Scalar> params;
  params.histogram.blur = Scalar(0.2);
  Perception<Scalar> out;
  perceive(img.view(), s.cylinder, Pose2<Scalar>(), s.extrinsics, s.camera, params, out);
  REQUIRE_FALSE(out.tiles.empty());
  for (const auto& [tile, seen] : out.tiles) {
    CAPTURE(tile);
    CHECK(seen[0] == Approx(0.8));
    for (int b : {2, 5, 8, 11}) CHECK(seen[b] == Approx(0.05));
    CHECK(seen.sum() == Approx(1));
  }
}

// perceive's output goes to the view filter unchanged.
static_assert(std::is_same<decltype(Perception<float>::tiles), PerceivedTiles<float>>::value,
              "Perception::tiles must be PerceivedTiles");

TEST_CASE("perceive rejects bad inputs naming the problem", "[room_awareness][perceive]") {
  const NaoScene<double> s;
  Perception<double> out;
  Image444 img(640, 480);
  const PerceptionParams<double> params{};
  CHECK_THROWS_WITH(Pose2d(std::numeric_limits<double>::quiet_NaN(), 0, 0), Catch::Contains("translation"));
  CHECK_THROWS_WITH(Pose2d(0, 0, std::numeric_limits<double>::quiet_NaN()), Catch::Contains("heading"));
  Image444 small(320, 240);
  CHECK_THROWS_WITH(perceive(small.view(), s.cylinder, Pose2d(), s.extrinsics, s.camera, params, out),
                    Catch::Contains("image size 320 x 240 does not match the camera's 640 x 480"));
  PerceptionParams<double> bad = params;
  bad.histogram.step = 0;
  CHECK_THROWS_WITH(perceive(img.view(), s.cylinder, Pose2d(), s.extrinsics, s.camera, bad, out),
                    Catch::Contains("step"));
  bad = params;
  bad.histogram.blur = 1.5;
  CHECK_THROWS_WITH(perceive(img.view(), s.cylinder, Pose2d(), s.extrinsics, s.camera, bad, out),
                    Catch::Contains("blur"));
  bad = params;
  bad.histogram.thresholds.c1 = 50;
  CHECK_THROWS_WITH(perceive(img.view(), s.cylinder, Pose2d(), s.extrinsics, s.camera, bad, out),
                    Catch::Contains("c1 <= c2"));
  bad = params;
  bad.projection.image_margin = -3;
  CHECK_THROWS_WITH(perceive(img.view(), s.cylinder, Pose2d(), s.extrinsics, s.camera, bad, out),
                    Catch::Contains("image_margin"));
  Quad<double> nan_quad;
  nan_quad.fill(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0));
  ColourHistogram<double> h;
  CHECK_THROWS_WITH(tile_histogram(img.view(), nan_quad, HistogramParams<double>{}, h), Catch::Contains("not finite"));
}

TEST_CASE("perceive does not allocate once its buffers are reserved or warm", "[room_awareness][perceive]") {
  const NaoScene<float> s;
  Image444 img(640, 480);
  img.fill(bin_colours()[4]);
  const std::vector<ObstacleDisc<float>> obstacles{{Eigen::Vector2f(1, 0), 0.2f}};
  const PerceptionParams<float> params{};
  long reserved = -1, warm = -1;
  {
    Perception<float> out;
    out.reserve(s.cylinder.tiles());
    reorient::testing::CountAllocations count;
    perceive(img.view(), s.cylinder, Pose2f(0.5f, 0.2f, 0.3f), s.extrinsics, s.camera, params, obstacles, out);
    reserved = count.count();
  }
  {
    Perception<float> out;
    perceive(img.view(), s.cylinder, Pose2f(), s.extrinsics, s.camera, params, out);
    reorient::testing::CountAllocations count;
    for (int i = 0; i < 5; ++i)
      perceive(img.view(), s.cylinder, Pose2f(0.1f * float(i), 0, 0.2f * float(i)), s.extrinsics, s.camera, params,
               obstacles, out);
    warm = count.count();
  }
  CHECK(reserved == 0);
  CHECK(warm == 0);
}

// ---------------------------------------------------------------------------------------------------------
// Light normalisation

TEST_CASE("With light normalisation an exposure change and a white-balance shift leave the tile histograms",
          "[room_awareness][histogram][light]") {
  const NaoScene<double> s;
  const Pose2<double> pose(0.3, -0.2, 0.4);
  TileProjection<double> proj;
  project_tiles(s.cylinder, pose, s.extrinsics, s.camera, TileProjectionParams<double>{}, proj);
  REQUIRE(proj.visible.size() >= 4u);
  std::mt19937 rng(42);
  Image444 img(640, 480);
  img.fill({128, 128, 128});
  paint_textured_tiles(img, proj, rng);
  PerceptionParams<double> fixed, normalised;
  normalised.histogram.normalise.emplace();
  for (const auto& [k, dcb, dcr] : {std::tuple{0.75, 6.0, -6.0}, std::tuple{1.25, -6.0, 6.0}}) {
    const Image444 other = relit(img, k, dcb, dcr);
    const double with = mean_tile_ssd(s, pose, img, other, normalised), without = mean_tile_ssd(s, pose, img, other, fixed);
    INFO("exposure " << k << ": SSD " << with << " normalised, " << without << " fixed thresholds");
    CHECK(with < 0.01);
    CHECK(without > 5 * with);
  }
  // The frame's light is reported with the perception.
  Perception<double> a;
  perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, normalised, a);
  CHECK(a.light.gain > 0);
  CHECK(a.light.y_mean > 70);
  CHECK(a.light.y_mean < 180);
}

TEST_CASE("With a floor reference an exposure change and a white-balance shift leave the tile histograms, "
          "whatever else is in view",
          "[room_awareness][histogram][light]") {
  const NaoScene<double> s;
  const Pose2<double> pose(0.3, -0.2, 0.4);
  TileProjection<double> proj;
  project_tiles(s.cylinder, pose, s.extrinsics, s.camera, TileProjectionParams<double>{}, proj);
  REQUIRE(proj.visible.size() >= 4u);
  PerceptionParams<double> fixed, floor;
  floor.histogram.normalise.emplace().floor.emplace();
  const FloorReferenceParams<double>& ref = *floor.histogram.normalise->floor;
  // The floor (everything but the tiles) in its reference colour with noise, each tile a textured patch.
  std::mt19937 rng(7);
  const auto clamp8 = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
  Image444 img(640, 480);
  std::normal_distribution<double> noise(0, 4);
  for (int py = 0; py < 480; ++py)
    for (int px = 0; px < 640; ++px)
      img.set(px, py, {clamp8(ref.y + noise(rng)), clamp8(ref.cb + noise(rng)), clamp8(ref.cr + noise(rng))});
  paint_textured_tiles(img, proj, rng);
  const auto mean_ssd = [&](const Image444& a_img, const Image444& b_img, const PerceptionParams<double>& p) {
    return mean_tile_ssd(s, pose, a_img, b_img, p);
  };
  // Under the nominal light the floor is its reference colour: the transform is the identity.
  Perception<double> nominal;
  perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, floor, nominal);
  CHECK(nominal.light.gain == Approx(1).margin(0.03));
  CHECK(nominal.light.cb_mean == Approx(128).margin(2));
  CHECK(nominal.light.cr_mean == Approx(128).margin(2));
  CHECK(mean_ssd(img, img, floor) == 0);
  for (const auto& [k, dcb, dcr] : {std::tuple{0.75, 6.0, -6.0}, std::tuple{1.25, -6.0, 6.0}}) {
    const Image444 other = relit(img, k, dcb, dcr);
    const double with = mean_ssd(img, other, floor), without = mean_ssd(img, other, fixed);
    INFO("exposure " << k << ": SSD " << with << " with the floor reference, " << without << " fixed thresholds");
    CHECK(with < 0.01);
    CHECK(without > 5 * with);
  }
  // What else is in view does not move a tile: repaint every other tile, the first keeps its histogram.
  Image444 repainted = img;
  for (std::size_t i = 1; i < proj.visible.size(); ++i)
    for (int py = 0; py < 480; ++py)
      for (int px = 0; px < 640; ++px)
        if (inside_quad(proj.visible[i].corners, px + 0.5, py + 0.5)) repainted.set(px, py, {230, 90, 170});
  Perception<double> a, b;
  perceive(img.view(), s.cylinder, pose, s.extrinsics, s.camera, floor, a);
  perceive(repainted.view(), s.cylinder, pose, s.extrinsics, s.camera, floor, b);
  REQUIRE(a.tiles.front().first == b.tiles.front().first);
  CHECK((a.tiles.front().second - b.tiles.front().second).squaredNorm() == 0);
}

TEST_CASE("A floor patch that is not the reference keeps the last usable frame's light",
          "[room_awareness][histogram][light]") {
  const NaoScene<double> s;
  const Pose2<double> pose(0.3, -0.2, 0.4);
  PerceptionParams<double> floor;
  floor.histogram.normalise.emplace().floor.emplace();
  const FloorReferenceParams<double>& ref = *floor.histogram.normalise->floor;
  Image444 carpet(640, 480), grey(640, 480);
  // The carpet 20 % darker than nominal; a grey hall floor beyond it.
  carpet.fill({static_cast<std::uint8_t>(0.8 * ref.y), static_cast<std::uint8_t>(ref.cb), static_cast<std::uint8_t>(ref.cr)});
  grey.fill({120, 128, 128});
  Perception<double> seen;
  perceive(carpet.view(), s.cylinder, pose, s.extrinsics, s.camera, floor, seen);
  const double gain = seen.light.gain;
  CHECK(gain == Approx(1 / 0.8).epsilon(0.02));
  perceive(grey.view(), s.cylinder, pose, s.extrinsics, s.camera, floor, seen);
  CHECK(seen.light.gain == gain);
  Perception<double> fresh;
  perceive(grey.view(), s.cylinder, pose, s.extrinsics, s.camera, floor, fresh);
  CHECK(fresh.light.gain == 1);
  CHECK(fresh.light.y_mean == 128);
  // Looking up (the patch behind the image): not usable either.
  const CameraExtrinsics<double> up = CameraExtrinsics<double>::nao_top_camera(0.0, -1.2);
  CHECK_FALSE(floor_light(carpet.view(), up, s.camera, *floor.histogram.normalise));
}

TEST_CASE("Bad light normalisation parameters name the field", "[room_awareness][histogram][light]") {
  LightNormalisationParams<double> p;
  p.spread = 0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("spread"));
  p = {};
  p.sample_step = 0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("sample_step"));
  HistogramParams<double> h;
  h.normalise.emplace().min_spread = -1;
  CHECK_THROWS_WITH(h.validate(), Catch::Contains("min_spread"));
  LightNormalisationParams<double> f;
  f.floor.emplace().far = 1.0;
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("far"));
  f.floor.emplace().cb = 300;
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("cb"));
  f.floor.emplace().max_chroma_offset = std::nan("");
  CHECK_THROWS_WITH(f.validate(), Catch::Contains("max_chroma_offset"));
}
