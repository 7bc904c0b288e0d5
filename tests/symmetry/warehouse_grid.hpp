#pragma once
// A SLAM-like occupancy grid of a warehouse for the map-analysis benchmarks: 4000 × 4000 cells of 5 cm,
// a 180 m × 140 m building whose racks repeat under a half turn about the grid's centre but under no
// mirror, never-observed cells outside the walls, one-cell scan noise along every wall (drawn
// independently on the two twins, so the symmetry holds only to a cell) and 300 isolated speckles.
// `dense` makes every rack a shelving comb with a bay divider every 0.4 m on both sides — more than three
// times the wall border of the plain racks.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace reorient::testing {

struct WarehouseGrid {
  int size{4000};
  double resolution{0.05};
  bool dense{false};
  unsigned seed{11};
  int speckles{300};
};

/// PGM values as map_server's trinary mode reads them (negate 0).
constexpr std::uint8_t kWarehouseOccupied = 0, kWarehouseFree = 254, kWarehouseUnknown = 205;

inline cv::Mat warehouse_cells(const WarehouseGrid& spec) {
  const int n = spec.size;
  cv::Mat img(n, n, CV_8UC1, cv::Scalar(kWarehouseUnknown));
  std::mt19937 rng(spec.seed);
  auto uniform = [&](int lo, int hi) { return lo + static_cast<int>(rng() % static_cast<unsigned>(hi - lo + 1)); };
  const int x0 = n / 20, x1 = n - 1 - n / 20, y0 = n * 3 / 20, y1 = n - 1 - n * 3 / 20;
  cv::rectangle(img, cv::Point(x0, y0), cv::Point(x1, y1), cv::Scalar(kWarehouseFree), cv::FILLED);
  cv::rectangle(img, cv::Point(x0, y0), cv::Point(x1, y1), cv::Scalar(kWarehouseOccupied), 4);

  // Racks in the left half; the right half is their half turn.
  const int depth = 24, tooth = 16, pitch = 8;
  const int row_step = spec.dense ? 100 : 80;
  for (int y = y0 + 60; y + depth + tooth + 40 < y1; y += row_step) {
    for (int x = x0 + 40 + uniform(0, 60); x < n / 2 - 60;) {
      const int length = std::min(uniform(200, 600), n / 2 - 40 - x);
      if (length < 60) break;
      cv::rectangle(img, cv::Rect(x, y, length, depth), cv::Scalar(kWarehouseOccupied), cv::FILLED);
      if (spec.dense)
        for (int b = x; b + 2 <= x + length; b += pitch) {
          cv::rectangle(img, cv::Rect(b, y - tooth, 2, tooth), cv::Scalar(kWarehouseOccupied), cv::FILLED);
          cv::rectangle(img, cv::Rect(b, y + depth, 2, tooth), cv::Scalar(kWarehouseOccupied), cv::FILLED);
        }
      x += length + uniform(60, 120);
    }
  }
  for (int y = 0; y < n; ++y)
    for (int x = n / 2; x < n; ++x) img.at<std::uint8_t>(y, x) = img.at<std::uint8_t>(n - 1 - y, n - 1 - x);

  // Scan noise: a third of the free cells sharing an edge with a wall read occupied.
  const cv::Mat occupied = img == kWarehouseOccupied;
  cv::Mat grown;
  cv::dilate(occupied, grown, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  for (int y = 1; y + 1 < n; ++y)
    for (int x = 1; x + 1 < n; ++x)
      if (grown.at<std::uint8_t>(y, x) && img.at<std::uint8_t>(y, x) == kWarehouseFree && rng() % 3 == 0)
        img.at<std::uint8_t>(y, x) = kWarehouseOccupied;

  // Speckle: isolated occupied cells in free space.
  for (int placed = 0; placed < spec.speckles;) {
    const int x = uniform(x0 + 2, x1 - 2), y = uniform(y0 + 2, y1 - 2);
    if (cv::countNonZero(img(cv::Rect(x - 1, y - 1, 3, 3)) != kWarehouseFree) > 0) continue;
    img.at<std::uint8_t>(y, x) = kWarehouseOccupied;
    ++placed;
  }
  return img;
}

/// Writes `name`.pgm and `name`.yaml (map_server format, origin at the grid's lower-left corner) into
/// `dir`; returns the YAML's path.
inline std::string write_warehouse(const WarehouseGrid& spec, const std::filesystem::path& dir, const std::string& name) {
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / (name + ".pgm")).string(), warehouse_cells(spec));
  const std::filesystem::path yaml = dir / (name + ".yaml");
  std::ofstream out(yaml);
  const double half = spec.size * spec.resolution / 2;
  out << "image: " << name << ".pgm\nresolution: " << spec.resolution << "\norigin: [" << -half << ", " << -half
      << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return yaml.string();
}

}  // namespace reorient::testing
