// BM_RoomAwarenessFrame: what one camera frame costs the room-awareness — perception of the frame and the
// feature's update (view filter, confidences, learning) — for the configurations of the parameter study
// (docs/experiments.md, "Parameter study"): Args width, histogram step, tile rows, tile columns, view
// particles, distance kind (0 ssd, 1 chi2, 2 patch). BM_RoomAwarenessFrameBaseline runs the thesis'
// configuration (160 px, step 1, 2 × 26 tiles, 100 particles, ssd) under the same Args, so that every
// configuration's ratio to the thesis' is measured in the same run.
//
// Scene: the SPL field's cylinder (r = 4 m), a NAO v4 top camera on a robot near the field centre whose head
// sweeps ±1.2 rad, a synthetic YUYV room frame (the perception bench's), double precision as the trials.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/image_view.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/view_motion_models.hpp"
#include "reorient/geometry/camera_mount.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace {

using namespace reorient;

/// A YUYV room of random 8-px blocks with per-pixel noise (fixed seed).
std::vector<std::uint8_t> room_frame(int width, int height) {
  std::mt19937 rng(7);
  std::normal_distribution<double> luma(0, 45), chroma(0, 22), noise(0, 5);
  const int block = 8, bw = (width + block - 1) / block, bh = (height + block - 1) / block;
  std::vector<double> base(static_cast<std::size_t>(3 * bw * bh));
  for (std::size_t i = 0; i < base.size(); ++i) base[i] = 128 + (i % 3 == 0 ? luma(rng) : chroma(rng));
  const auto clamp8 = [](double v) { return static_cast<std::uint8_t>(std::min(255.0, std::max(0.0, v + 0.5))); };
  std::vector<std::uint8_t> out(static_cast<std::size_t>(width * height * 2));
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; c += 2) {
      const double* b = &base[static_cast<std::size_t>(3 * ((r / block) * bw + c / block))];
      std::uint8_t* o = &out[static_cast<std::size_t>((r * width + c) * 2)];
      o[0] = clamp8(b[0] + noise(rng));
      o[1] = clamp8(b[1] + noise(rng));
      o[2] = clamp8(b[0] + noise(rng));
      o[3] = clamp8(b[2] + noise(rng));
    }
  return out;
}

struct Config {
  int width, step, rows, columns, particles;
  ViewDistanceKind distance;
};

Config config_of(const benchmark::State& state) {
  const auto kind = state.range(5);
  return Config{static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), static_cast<int>(state.range(2)),
                static_cast<int>(state.range(3)), static_cast<int>(state.range(4)),
                kind == 0 ? ViewDistanceKind::ssd : kind == 1 ? ViewDistanceKind::chi2 : ViewDistanceKind::patch};
}

void run_frames(benchmark::State& state, const Config& c) {
  const int height = c.width * 3 / 4;
  const PinholeCamerad camera = PinholeCamerad::nao_v4(c.width, height);
  const std::vector<std::uint8_t> frame = room_frame(c.width, height);
  const ImageView image(frame.data(), c.width, height, 2 * static_cast<std::ptrdiff_t>(c.width), PixelFormat::yuyv);
  RoomAwarenessParams<double> params;
  params.cylinder.rows = c.rows;
  params.cylinder.columns = c.columns;
  params.filter.particles = static_cast<std::size_t>(c.particles);
  params.filter.distance.kind = c.distance;
  PerceptionParams<double> perception;
  perception.histogram.step = c.step;
  const SymmetryGroupd group(2, Eigen::Vector2d::Zero());
  RoomAwarenessd feature(group, params);
  const CameraMount<double> mount{};
  const Pose2d robot(0.3, -0.2, 0.05);
  Perception<double> seen;
  const auto head = [](int k) { return 1.2 * std::sin(0.05 * k); };
  const auto frame_at = [&](int k, bool train) {
    perceive(image, feature.cylinder(), robot, head_extrinsics(mount, head(k), 0.0), camera, perception, seen);
    const CameraMotion<double> motion{camera_view(robot, head(k - 1), 0.0, mount), camera_view(robot, head(k), 0.0, mount)};
    return feature.update(seen.tiles, motion, robot, train).available;
  };
  for (int k = 0; k < 200; ++k) frame_at(k, true);  // a trained background, as in a trial
  int k = 200;
  for (auto _ : state) benchmark::DoNotOptimize(frame_at(k++, false));
  state.SetItemsProcessed(state.iterations());
}

void BM_RoomAwarenessFrame(benchmark::State& state) { run_frames(state, config_of(state)); }
void BM_RoomAwarenessFrameBaseline(benchmark::State& state) {
  run_frames(state, Config{160, 1, 2, 26, 100, ViewDistanceKind::ssd});
}

/// The study's configurations: the thesis' and one parameter changed at a time.
void study(benchmark::internal::Benchmark* b) {
  b->ArgNames({"width", "step", "rows", "columns", "particles", "distance"});
  b->Args({160, 1, 2, 26, 100, 0});  // the thesis' configuration
  for (int p : {25, 50, 200, 400}) b->Args({160, 1, 2, 26, p, 0});
  for (int d : {1, 2}) b->Args({160, 1, 2, 26, 100, d});
  for (auto [r, col] : {std::pair{1, 26}, std::pair{2, 16}, std::pair{2, 52}, std::pair{4, 26}})
    b->Args({160, 1, r, col, 100, 0});
  for (int s : {2, 4}) b->Args({160, s, 2, 26, 100, 0});
  b->Args({320, 1, 2, 26, 100, 0});
  b->Args({320, 2, 2, 26, 100, 0});
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_RoomAwarenessFrame)->Apply(study);
BENCHMARK(BM_RoomAwarenessFrameBaseline)->Apply(study);

}  // namespace
