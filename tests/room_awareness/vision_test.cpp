// The OpenCV vision wing: cv::Mat views, BGR ↔ YCbCr conversions, tile drawing, and the perception
// pipeline on a rendered BGR scene.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/vision/opencv_image.hpp"

using namespace reorient;

namespace {

cv::Vec3b ycbcr_of(const cv::Vec3b& bgr) {
  const cv::Mat one(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  return bgr_to_ycbcr444(one).at<cv::Vec3b>(0, 0);
}

int bin_of_bgr(const cv::Vec3b& bgr) {
  const cv::Vec3b c = ycbcr_of(bgr);
  return colour_bin(c[0] - 128, c[1] - 128, c[2] - 128);
}

std::vector<cv::Point> integer_quad(const ProjectedTile<double>& t) {
  std::vector<cv::Point> pts;
  for (const auto& c : t.corners) pts.emplace_back(cvRound(c.x()), cvRound(c.y()));
  return pts;
}

}  // namespace

TEST_CASE("view_of wraps cv::Mat images without copying and checks their type", "[vision]") {
  cv::Mat ycc(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  ycc.at<cv::Vec3b>(2, 5) = cv::Vec3b(1, 2, 3);
  const ImageView v = view_of(ycc, PixelFormat::ycbcr444);
  CHECK(v.width() == 8);
  CHECK(v.height() == 6);
  CHECK(v.data() == ycc.data);
  CHECK(v.at(5, 2).cb == 2);
  // A sub-matrix keeps its parent's row stride.
  const cv::Mat roi = ycc(cv::Rect(4, 1, 2, 3));
  const ImageView r = view_of(roi, PixelFormat::ycbcr444);
  CHECK(r.stride() == 24);
  CHECK(r.at(1, 1).cr == 3);

  cv::Mat yuyv(4, 6, CV_8UC2, cv::Scalar(0, 0));
  yuyv.at<cv::Vec2b>(0, 3) = cv::Vec2b(77, 99);  // second pixel of pair 1: Y1 and V
  const ImageView y = view_of(yuyv, PixelFormat::yuyv);
  CHECK(y.at(3, 0).y == 77);
  CHECK(y.at(2, 0).cr == 99);

  CHECK_THROWS_WITH(view_of(yuyv, PixelFormat::ycbcr444), Catch::Contains("CV_8UC3") && Catch::Contains("CV_8UC2"));
  CHECK_THROWS_WITH(view_of(cv::Mat(4, 4, CV_16UC3), PixelFormat::ycbcr444), Catch::Contains("CV_16UC3"));
  CHECK_THROWS_WITH(view_of(cv::Mat(), PixelFormat::yuyv), Catch::Contains("empty"));
  CHECK_THROWS_WITH(view_of(cv::Mat(4, 5, CV_8UC2), PixelFormat::yuyv), Catch::Contains("even width"));
  const int sizes[] = {2, 2, 2};
  CHECK_THROWS_WITH(view_of(cv::Mat(3, sizes, CV_8UC3), PixelFormat::ycbcr444), Catch::Contains("2-D"));
}

TEST_CASE("BGR to YCbCr 4:4:4 puts Cb before Cr", "[vision]") {
  // Full-range BT.601: Y = 0.299 R + 0.587 G + 0.114 B, Cb = 128 + 0.564 (B − Y), Cr = 128 + 0.713 (R − Y).
  CHECK(ycbcr_of({255, 255, 255}) == cv::Vec3b(255, 128, 128));
  CHECK(ycbcr_of({0, 0, 0}) == cv::Vec3b(0, 128, 128));
  const cv::Vec3b blue = ycbcr_of({255, 0, 0});
  CHECK(int(blue[0]) == Approx(29).margin(1));
  CHECK(int(blue[1]) == 255);  // Cb saturates for pure blue
  CHECK(int(blue[2]) == Approx(107).margin(1));
  const cv::Vec3b red = ycbcr_of({0, 0, 255});
  CHECK(int(red[0]) == Approx(76).margin(1));
  CHECK(int(red[1]) == Approx(85).margin(1));
  CHECK(int(red[2]) == 255);
  CHECK_THROWS_WITH(bgr_to_ycbcr444(cv::Mat(2, 2, CV_8UC1)), Catch::Contains("CV_8UC3"));
}

TEST_CASE("BGR to YUYV keeps Y per pixel and averages each pair's chroma", "[vision]") {
  cv::Mat bgr(1, 4, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {255, 0, 0};  // blue
  bgr.at<cv::Vec3b>(0, 1) = {0, 0, 255};  // red
  bgr.at<cv::Vec3b>(0, 2) = {0, 255, 0};
  bgr.at<cv::Vec3b>(0, 3) = {0, 255, 0};
  const cv::Mat yuyv = bgr_to_yuyv(bgr);
  REQUIRE(yuyv.type() == CV_8UC2);
  const cv::Mat ycc = bgr_to_ycbcr444(bgr);
  const auto px = [&](int x) { return ycc.at<cv::Vec3b>(0, x); };
  const std::uint8_t* p = yuyv.ptr<std::uint8_t>(0);
  CHECK(p[0] == px(0)[0]);
  CHECK(p[2] == px(1)[0]);
  CHECK(int(p[1]) == (px(0)[1] + px(1)[1] + 1) / 2);
  CHECK(int(p[3]) == (px(0)[2] + px(1)[2] + 1) / 2);
  CHECK(p[5] == px(2)[1]);  // a uniform pair keeps its chroma
  CHECK_THROWS_WITH(bgr_to_yuyv(cv::Mat(2, 3, CV_8UC3)), Catch::Contains("even width"));
  // YUYV → 4:4:4 gives each pixel its pair's chroma.
  const cv::Mat back = yuyv_to_ycbcr444(yuyv);
  CHECK(back.at<cv::Vec3b>(0, 1)[0] == px(1)[0]);
  CHECK(int(back.at<cv::Vec3b>(0, 1)[1]) == int(p[1]));
}

TEST_CASE("Colour conversions invert each other to a few grey levels", "[vision]") {
  cv::Mat bgr(16, 16, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  cv::Mat back = ycbcr444_to_bgr(bgr_to_ycbcr444(bgr));
  CHECK(cv::norm(bgr, back, cv::NORM_INF) <= 3);
  // With uniform pixel pairs the YUYV round trip is as good.
  cv::Mat pairs;
  cv::resize(bgr(cv::Rect(0, 0, 8, 16)), pairs, cv::Size(16, 16), 0, 0, cv::INTER_NEAREST);
  back = yuyv_to_bgr(bgr_to_yuyv(pairs));
  CHECK(cv::norm(pairs, back, cv::NORM_INF) <= 3);
}

TEST_CASE("A rendered BGR scene gives the same histograms through YCbCr 4:4:4 and YUYV", "[vision]") {
  const Cylinderd cylinder;
  const auto camera = PinholeCamerad::nao_v4();
  const auto extrinsics = CameraExtrinsicsd::nao_top_camera(0.2, 0.05);
  const Pose2d pose(0.5, -0.3, -0.1);
  Perception<double> a, b;
  project_tiles(cylinder, pose, extrinsics, camera, TileProjectionParams<double>{}, a.projection);
  REQUIRE(a.projection.visible.size() >= 4u);
  const std::array<cv::Vec3b, 6> palette{cv::Vec3b{0, 0, 255},   cv::Vec3b{0, 255, 0},     cv::Vec3b{255, 0, 0},
                                         cv::Vec3b{0, 255, 255}, cv::Vec3b{255, 255, 255}, cv::Vec3b{40, 40, 40}};
  cv::Mat scene(480, 640, CV_8UC3, cv::Scalar(128, 0, 128));
  for (const auto& t : a.projection.visible) {
    const cv::Vec3b& c = palette[std::size_t(t.tile) % palette.size()];
    cv::fillConvexPoly(scene, integer_quad(t), cv::Scalar(c[0], c[1], c[2]));
  }
  const cv::Mat ycc = bgr_to_ycbcr444(scene), yuyv = bgr_to_yuyv(scene);
  const PerceptionParams<double> params{};
  perceive(view_of(ycc, PixelFormat::ycbcr444), cylinder, pose, extrinsics, camera, params, a);
  perceive(view_of(yuyv, PixelFormat::yuyv), cylinder, pose, extrinsics, camera, params, b);
  REQUIRE(a.tiles.size() == b.tiles.size());
  for (std::size_t i = 0; i < a.tiles.size(); ++i) {
    const int tile = a.tiles[i].first;
    CAPTURE(tile);
    REQUIRE(b.tiles[i].first == tile);
    const int expected = bin_of_bgr(palette[std::size_t(tile) % palette.size()]);
    // Rounded integer corners leave a pixel-wide border of other colours.
    CHECK(a.tiles[i].second[expected] > 0.95);
    CHECK(b.tiles[i].second[expected] > 0.95);
    CHECK((a.tiles[i].second - b.tiles[i].second).cwiseAbs().sum() < 0.03);
  }
}

TEST_CASE("draw_tiles outlines visible and excluded tiles in their colours", "[vision]") {
  const Cylinderd cylinder;
  const auto camera = PinholeCamerad::nao_v4();
  const auto extrinsics = CameraExtrinsicsd::nao_top_camera();
  TileProjection<double> p;
  project_tiles(cylinder, Pose2d(), extrinsics, camera, TileProjectionParams<double>{}, p);
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  TileDrawStyle style;
  style.labels = true;
  style.excluded_thickness = 3;  // wide enough for full-colour pixels under anti-aliasing
  draw_tiles(img, p, style);
  const auto colour_near = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& c) {
    const Eigen::Vector2d m = (a + b) / 2;
    // The anti-aliased line's brightest pixel near the edge's midpoint has the style's colour.
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cvRound(m.x()) + dx, y = cvRound(m.y()) + dy;
        if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
        if (img.at<cv::Vec3b>(y, x) == cv::Vec3b(uchar(c[0]), uchar(c[1]), uchar(c[2]))) return true;
      }
    return false;
  };
  const auto* t0 = &p.visible.front();
  CHECK(colour_near(t0->corners[2], t0->corners[3], style.visible));  // top edge of a visible tile
  const ProjectedTile<double>* partly = nullptr;
  for (const auto& t : p.excluded)
    if (t.tile == 2) partly = &t;
  REQUIRE(partly != nullptr);
  REQUIRE(partly->exclusion == TileExclusion::partly_outside_image);
  // Its bottom edge starts inside the image (at the a0 corner) and leaves it; no other tile shares it.
  const Eigen::Vector2d a = partly->corners[0], b = a + 0.05 * (partly->corners[1] - a);
  REQUIRE(camera.contains(b));
  CHECK(colour_near(a, b, style.excluded));
  CHECK(cv::countNonZero(img.reshape(1)) > 1000);
  cv::Mat grey(480, 640, CV_8UC1);
  CHECK_THROWS_WITH(draw_tiles(grey, p), Catch::Contains("CV_8UC3"));
}
