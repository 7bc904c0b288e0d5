// Plots of a reorienting localization's frames, OpenCV drawing only. Every plot carries a title,
// labelled axes or a legend, so that a PNG can be read without this code at hand.
#include "reorient/plots/plots.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"
#include "reorient/vision/opencv_image.hpp"
#include "drawing.hpp"

namespace reorient::plots {

namespace {

using namespace drawing;

const cv::Scalar kTruth{200, 90, 0};     // blue: ground truth
const cv::Scalar kEstimate{0, 0, 220};   // red: MCL estimate
const cv::Scalar kFlip{180, 0, 180};     // magenta: flip commands
const cv::Scalar kPurge{0, 140, 255};    // orange: purge commands

std::string caption(const Frame& r) {
  return "t = " + fmt(r.time, 1) + " s (" + to_string(r.phase) + " phase, frame " + std::to_string(r.frame) + ")";
}

}  // namespace

cv::Mat plot_confidence_history(const std::vector<Frame>& records, const std::string& title) {
  REORIENT_CHECK(!records.empty(), "plot_confidence_history: no frames recorded");
  const int W = 1200, H = 560, left = 80, right = 230, top = 60, bottom = 70;
  const int pw = W - left - right, ph = H - top - bottom;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const double t0 = records.front().time, t1 = std::max(records.back().time, t0 + 1e-6);
  const Chart chart{cv::Rect(left, top, pw, ph), t0, t1, 0.0, 1.0};
  const auto X = [&](double t) { return chart.x(t); };
  const auto Y = [&](double c) { return chart.y(c); };

  // Training phase shaded: there the pose is trusted and the controller does not run (§4.3).
  const double tb = std::min(std::max(0.0, t0), t1);
  cv::rectangle(img, {X(t0), top}, {X(tb), top + ph}, kTrainingShade, cv::FILLED);
  draw_frame(img, chart, "time from the start of the trial phase [s]", "fused confidence c_m", title);

  // The curves: only where the feature reported evidence (the controller ignores the rest).
  std::size_t n = 0;
  for (const auto& r : records) n = std::max(n, r.confidence.size());
  for (std::size_t m = 0; m < n; ++m) {
    const cv::Scalar c = series_colour(static_cast<int>(m));
    for (std::size_t i = 1; i < records.size(); ++i) {
      const auto& a = records[i - 1];
      const auto& b = records[i];
      if (!a.evidence_available || !b.evidence_available || a.confidence.size() <= m || b.confidence.size() <= m)
        continue;
      cv::line(img, {X(a.time), Y(a.confidence[m])}, {X(b.time), Y(b.confidence[m])}, c, 2, cv::LINE_AA);
    }
  }
  // Phase boundary and commands (Fig. 3.23: the confidences restart from 0 after each command).
  if (t0 <= 0 && t1 >= 0) {
    dashed_vline(img, X(0), top, top + ph, kBlack, 2);
    // Below the curves' usual range near 1, so the labels do not hide them.
    text(img, "<- training", {X(0) - 100, top + ph / 2}, 0.5, kBlack);
    text(img, "trial ->", {X(0) + 6, top + ph / 2 + 20}, 0.5, kBlack);
  }
  int label_row = 0;
  for (const auto& r : records) {
    const auto cmd = r.decision.command;
    if (cmd == ReorientationCommand::none) continue;
    const cv::Scalar c = cmd == ReorientationCommand::flip ? kFlip : kPurge;
    cv::line(img, {X(r.time), top}, {X(r.time), top + ph}, c, 2, cv::LINE_AA);
    const std::string lab = (cmd == ReorientationCommand::flip ? "flip(" + std::to_string(r.decision.m) + ")"
                                                              : std::string("purge")) +
                            " " + fmt(r.time, 1) + " s";
    text(img, lab, {X(r.time) + 5, top + 40 + 18 * (label_row++ % 4)}, 0.5, c, 1);
  }
  // Legend.
  int ly = top + 20;
  const int lx = left + pw + 15;
  for (std::size_t m = 0; m < n; ++m) {
    legend_entry(img, {lx, ly}, series_colour(static_cast<int>(m)),
                 "c_" + std::to_string(m) + (m == 0 ? " (estimate)" : " (twin g_" + std::to_string(m) + ")"));
    ly += 24;
  }
  legend_entry(img, {lx, ly}, kFlip, "flip command");
  ly += 24;
  legend_entry(img, {lx, ly}, kPurge, "purge command");
  ly += 24;
  legend_training(img, {lx, ly});
  ly += 24;
  text(img, "gaps: no evidence", {lx, ly}, 0.5, kGrey);
  return img;
}

namespace {

/// A top view of the world rectangle [lo, hi] at a fixed scale, with room for a title and a legend.
struct TopView {
  Eigen::Vector2d lo, hi;
  double scale;  // px per metre
  int margin{40}, top{50}, legend_h{60};
  int width() const { return static_cast<int>((hi.x() - lo.x()) * scale) + 2 * margin; }
  int height() const { return static_cast<int>((hi.y() - lo.y()) * scale) + top + margin + legend_h; }
  cv::Point operator()(const Eigen::Vector2d& p) const {
    return cv::Point(margin + static_cast<int>(std::lround((p.x() - lo.x()) * scale)),
                     top + static_cast<int>(std::lround((hi.y() - p.y()) * scale)));
  }
};

/// Metre ticks along the lower and left edges of the view, so positions can be read off.
void draw_ticks(cv::Mat& img, const TopView& P) {
  for (int x = static_cast<int>(std::ceil(P.lo.x())); x <= static_cast<int>(std::floor(P.hi.x())); ++x) {
    const cv::Point p = P({double(x), P.lo.y()});
    cv::line(img, p, {p.x, p.y + 6}, kBlack, 1);
    text_centered(img, std::to_string(x), {p.x, p.y + 20}, 0.45, kBlack);
  }
  for (int y = static_cast<int>(std::ceil(P.lo.y())); y <= static_cast<int>(std::floor(P.hi.y())); ++y) {
    const cv::Point p = P({P.lo.x(), double(y)});
    cv::line(img, p, {p.x - 6, p.y}, kBlack, 1);
    text(img, std::to_string(y), {p.x - 26, p.y + 5}, 0.45, kBlack);
  }
  text(img, "x [m]", {img.cols - P.margin - 40, img.rows - P.legend_h - 2}, 0.45, kBlack);
  text(img, "y [m]", {4, P.top + 14}, 0.45, kBlack);
}

/// The MCL particles, the estimate and the truth, the title and the legend (with `landmarks` naming the
/// world's own marker colour), on top of a drawn world.
void draw_belief(cv::Mat& img, const TopView& P, const Frame& r, const cv::Scalar& landmark_colour,
                 const std::string& landmarks) {
  // Particles: short arrows, shade by weight relative to the heaviest (uniform weights: all dark).
  double wmax = 0;
  for (const auto& p : r.mcl_particles) wmax = std::max(wmax, p.weight);
  for (const auto& p : r.mcl_particles) {
    const double f = wmax > 0 ? p.weight / wmax : 1.0;
    // Black (heaviest) to mid grey: light shades vanish on the carpet.
    const int g = static_cast<int>(std::lround(130 * (1 - f)));
    const cv::Scalar c(g, g, g);
    const Eigen::Vector2d a = p.pose.translation();
    const Eigen::Vector2d b = a + 0.12 * Eigen::Vector2d(std::cos(p.pose.heading()), std::sin(p.pose.heading()));
    cv::line(img, P(a), P(b), c, 1, cv::LINE_AA);
    cv::circle(img, P(a), 2, c, cv::FILLED);
  }
  const auto big_arrow = [&](const Pose2d& q, const cv::Scalar& c, int thick, int radius) {
    const Eigen::Vector2d a = q.translation();
    const Eigen::Vector2d b = a + 0.45 * Eigen::Vector2d(std::cos(q.heading()), std::sin(q.heading()));
    cv::circle(img, P(a), radius, c, 2, cv::LINE_AA);
    cv::arrowedLine(img, P(a), P(b), c, thick, cv::LINE_AA, 0, 0.3);
  };
  // The estimate wide and the truth thin on top, so both stay visible when they coincide.
  big_arrow(r.estimate, kEstimate, 7, 10);
  big_arrow(r.truth, kTruth, 2, 5);

  text(img, "MCL particles, " + caption(r), {P.margin, 30}, 0.6, kBlack, 2);
  int lx = P.margin, ly = img.rows - P.legend_h + 30;
  legend_entry(img, {lx, ly}, kTruth, "true pose");
  lx += 150;
  legend_entry(img, {lx, ly}, kEstimate, "MCL estimate");
  lx += 170;
  legend_entry(img, {lx, ly}, cv::Scalar(40, 40, 40), "particles (darker = heavier)", true);
  lx += 290;
  legend_entry(img, {lx, ly}, landmark_colour, landmarks, true);
  const std::string err = "estimate error " + fmt((r.estimate.translation() - r.truth.translation()).norm(), 2) +
                          " m, command: " + to_string(r.decision.command);
  text(img, err, {P.margin, ly + 22}, 0.5, kBlack);
}

}  // namespace

cv::Mat plot_field(const SplFieldModel<double>& field, const Frame& r) {
  const Eigen::Vector2d half = field.carpet_half_extent();
  const TopView P{-half, half, 110};
  cv::Mat img(P.height(), P.width(), CV_8UC3, kWhite);
  cv::rectangle(img, P({-half.x(), half.y()}), P({half.x(), -half.y()}), cv::Scalar(60, 150, 60), cv::FILLED);
  for (const auto& s : field.lines()) cv::line(img, P(s.a), P(s.b), kWhite, 3, cv::LINE_AA);
  const auto& circle = field.center_circle();
  cv::circle(img, P(circle.center), static_cast<int>(std::lround(circle.radius * P.scale)), kWhite, 3, cv::LINE_AA);
  for (const auto& m : field.penalty_marks()) cv::drawMarker(img, P(m), kWhite, cv::MARKER_CROSS, 12, 2);
  for (const auto& g : field.goal_posts()) cv::circle(img, P(g), 6, cv::Scalar(0, 220, 255), cv::FILLED, cv::LINE_AA);
  draw_ticks(img, P);
  draw_belief(img, P, r, cv::Scalar(0, 200, 255), "goal posts");
  return img;
}

cv::Mat plot_arena(const sim::ArenaGeometry& arena, const LandmarkMap<double>* landmarks,
                   const Eigen::Vector2d& symmetry_center, const Frame& r) {
  const Eigen::Vector2d c = arena.center(), half = arena.half_extent() + Eigen::Vector2d(0.3, 0.3);
  const TopView P{c - half, c + half, 80};
  cv::Mat img(P.height(), P.width(), CV_8UC3, kWhite);
  const auto polygon = [&](const std::vector<Eigen::Vector2d>& ring, const cv::Scalar& colour) {
    std::vector<cv::Point> pts;
    for (const auto& v : ring) pts.push_back(P(v));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA);
  };
  polygon(arena.outer, cv::Scalar(90, 90, 90));
  polygon(arena.floor, cv::Scalar(200, 185, 170));
  for (const auto& p : arena.pillars)
    cv::circle(img, P(p.center), static_cast<int>(std::lround(p.radius * P.scale)), cv::Scalar(40, 80, 200), cv::FILLED,
               cv::LINE_AA);
  if (landmarks)
    for (const auto& l : landmarks->landmarks())
      cv::drawMarker(img, P(l.position), cv::Scalar(0, 200, 255), cv::MARKER_DIAMOND, 10, 2);
  cv::drawMarker(img, P(symmetry_center), kBlack, cv::MARKER_CROSS, 14, 1);
  draw_ticks(img, P);
  draw_belief(img, P, r, cv::Scalar(0, 200, 255), "landmarks");
  return img;
}

cv::Mat plot_cylinder(const Cylinder<double>& cyl, const Frame& r) {
  const int left = 70, right = 30, top = 60, bottom = 130;
  const int pw = 26 * 38, ph = 320;
  const int W = left + pw + right, H = top + ph + bottom;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const double zmin = cyl.params().z_min, zmax = cyl.params().z_max;
  // x: polar angle about the cylinder centre, −180° … 180° left to right; y: height, up.
  const auto X = [&](double theta) {
    return left + static_cast<int>(std::lround((wrap_angle(theta) + pi_v<double>) / (2 * pi_v<double>) * pw));
  };
  const auto Y = [&](double z) { return top + static_cast<int>(std::lround((zmax - z) / (zmax - zmin) * ph)); };
  const auto tile_rect = [&](int tile, int col_extra) {
    const int c = cyl.column_of(tile), row = cyl.row_of(tile);
    const double a0 = cyl.params().first_column_angle + c * cyl.column_width();
    const double z0 = zmin + row * cyl.row_height();
    int x0 = X(a0), x1 = X(a0 + cyl.column_width());
    if (x1 <= x0) x1 += pw;  // the column that wraps at ±180°: drawn past the right edge, clipped below
    return cv::Rect(x0 + col_extra, Y(z0 + cyl.row_height()), x1 - x0, Y(z0) - Y(z0 + cyl.row_height()));
  };
  const cv::Rect plot_area(left, top, pw + 1, ph + 1);
  cv::Mat area = img(plot_area);
  // Perceived tiles of this frame shaded (their histograms were measured).
  for (int t : r.perceived_tiles) {
    cv::Rect rc = tile_rect(t, 0);
    for (int shift : {0, -pw}) {
      cv::Rect s(rc.x + shift - left, rc.y - top, rc.width, rc.height);
      s &= cv::Rect(0, 0, area.cols, area.rows);
      if (s.area() > 0) area(s).setTo(cv::Scalar(200, 235, 200));
    }
  }
  // Confidence windows about each twin's expected view point (§3.6.1).
  for (std::size_t m = 0; m < r.expected_views.size(); ++m) {
    const double th = r.expected_views[m].theta;
    const cv::Scalar c = series_colour(static_cast<int>(m));
    const int xa = X(th - r.confidence_window), xb = X(th + r.confidence_window);
    for (int y = top; y < top + ph; y += 8) {
      cv::line(img, {xa, y}, {xa, y + 4}, c, 1);
      cv::line(img, {xb, y}, {xb, y + 4}, c, 1);
    }
  }
  // Tile grid.
  for (int c = 0; c < cyl.columns(); ++c) {
    const int x = X(cyl.params().first_column_angle + c * cyl.column_width());
    cv::line(img, {x, top}, {x, top + ph}, kGrey, 1);
  }
  for (int row = 0; row <= cyl.rows(); ++row) cv::line(img, {left, Y(zmin + row * cyl.row_height())},
                                                      {left + pw, Y(zmin + row * cyl.row_height())}, kGrey, 1);
  cv::rectangle(img, {left, top}, {left + pw, top + ph}, kBlack, 1);
  // Column numbers above the grid, angle ticks below.
  for (int c = 0; c < cyl.columns(); ++c)
    text_centered(img, std::to_string(c), {X(cyl.column_angle(c)), top - 6}, 0.38, kGrey);
  for (int deg = -180; deg <= 180; deg += 45) {
    const int x = left + static_cast<int>(std::lround((deg + 180) / 360.0 * pw));
    cv::line(img, {x, top + ph}, {x, top + ph + 6}, kBlack, 1);
    text_centered(img, std::to_string(deg), {x, top + ph + 22}, 0.45, kBlack);
  }
  text_centered(img, "polar angle about the field centre [deg]  (column numbers on top)", {left + pw / 2, top + ph + 44},
               0.5, kBlack);
  for (double z = zmin; z <= zmax + 1e-9; z += cyl.row_height()) {
    cv::line(img, {left - 5, Y(z)}, {left, Y(z)}, kBlack, 1);
    text(img, fmt(z, 1), {left - 38, Y(z) + 5}, 0.45, kBlack);
  }
  text(img, "z [m]", {8, top - 8}, 0.45, kBlack);

  // View particles: area ∝ weight, so where the belief sits is visible at a glance.
  double wmax = 0;
  for (const auto& p : r.view_particles) wmax = std::max(wmax, p.weight);
  for (const auto& p : r.view_particles) {
    const double f = wmax > 0 ? p.weight / wmax : 1.0;
    const int rad = 2 + static_cast<int>(std::lround(5 * std::sqrt(f)));
    cv::circle(img, {X(p.theta), Y(p.z)}, rad, cv::Scalar(90, 40, 20), cv::FILLED, cv::LINE_AA);
  }
  // Expected view points θ_m of the estimate and its twins, and the true camera's view point.
  for (std::size_t m = 0; m < r.expected_views.size(); ++m) {
    const auto& v = r.expected_views[m];
    const cv::Point p(X(v.theta), Y(clamp_to_band(cyl, v.z)));
    const cv::Scalar c = series_colour(static_cast<int>(m));
    cv::drawMarker(img, p, c, cv::MARKER_TILTED_CROSS, 22, 3, cv::LINE_AA);
    const double conf = m < r.confidence.size() ? r.confidence[m] : 0.0;
    // Labels near the right edge go to the left of the marker so they stay inside the image.
    const std::string lab = "theta_" + std::to_string(m) + " c=" + fmt(conf, 2);
    const int lx = p.x + 130 > W ? p.x - 140 : p.x + 12;
    text(img, lab, {lx, p.y - 12}, 0.5, c, 2);
  }
  if (r.true_view)
    cv::drawMarker(img, {X(r.true_view->theta), Y(clamp_to_band(cyl, r.true_view->z))}, kTruth, cv::MARKER_DIAMOND,
                   34, 2, cv::LINE_AA);  // larger than the crosses, so it shows around θ_0 when they agree

  text(img, "View particles on the unrolled cylinder, " + caption(r), {left, 30}, 0.6, kBlack, 2);
  int lx = left, ly = top + ph + 80;
  legend_entry(img, {lx, ly}, cv::Scalar(90, 40, 20), "view particle (area ~ weight)", true);
  lx += 300;
  cv::drawMarker(img, {lx + 12, ly - 5}, series_colour(0), cv::MARKER_TILTED_CROSS, 14, 2);
  text(img, "expected view of estimate (theta_0) / twins, dashed: window", {lx + 32, ly}, 0.5, kBlack);
  ly += 24;
  lx = left;
  cv::drawMarker(img, {lx + 12, ly - 5}, kTruth, cv::MARKER_DIAMOND, 14, 2);
  text(img, "true view point", {lx + 32, ly}, 0.5, kBlack);
  lx += 300;
  cv::rectangle(img, {lx, ly - 12}, {lx + 24, ly}, cv::Scalar(200, 235, 200), cv::FILLED);
  text(img, "tiles perceived this frame", {lx + 32, ly}, 0.5, kBlack);
  return img;
}

cv::Mat plot_camera(const Frame& r) {
  REORIENT_CHECK(!r.image.empty(), "plot_camera: frame ", r.frame, " carries no image");
  // Enlarge small batch images (160 × 120) to about 640 px wide, pixel-exact, then draw the tiles at
  // the enlarged scale so their outlines stay thin and legible.
  const int k = std::max(1, 640 / r.image.cols);
  cv::Mat big;
  cv::resize(r.image, big, cv::Size(), k, k, cv::INTER_NEAREST);
  auto scaled = [&](std::vector<ProjectedTile<double>> tiles) {
    for (auto& t : tiles)
      for (auto& c : t.corners) c = (c + Eigen::Vector2d(0.5, 0.5)) * k - Eigen::Vector2d(0.5, 0.5);
    return tiles;
  };
  TileDrawStyle style;
  style.labels = true;
  draw_tiles(big, scaled(r.projection.visible), scaled(r.projection.excluded), style);
  const int bar = 70;
  cv::Mat img(big.rows + bar, big.cols, CV_8UC3, kWhite);
  big.copyTo(img(cv::Rect(0, bar, big.cols, big.rows)));
  text(img, "Camera image, " + caption(r), {8, 24}, 0.55, kBlack, 2);
  text(img, "head yaw " + fmt(r.head_yaw * 180 / pi_v<double>, 0) + " deg; tiles projected with the MCL estimate:",
       {8, 46}, 0.45, kBlack);
  cv::line(img, {8, 60}, {30, 60}, TileDrawStyle{}.visible, 2);
  text(img, "visible (" + std::to_string(r.projection.visible.size()) + ")", {36, 64}, 0.45, kBlack);
  cv::line(img, {160, 60}, {182, 60}, TileDrawStyle{}.excluded, 2);
  text(img, "excluded (" + std::to_string(r.projection.excluded.size()) + ")", {188, 64}, 0.45, kBlack);
  return img;
}

}  // namespace reorient::plots
