// Room-awareness per camera frame (docs/room-awareness.md) against the floors of the work it does: perception
// of a NAO frame against one read of the frame, pixel classification against the bare loads, one view-filter
// cycle against the histogram distances it evaluates, and learning a frame against copying its histograms.
//
// Scene: the thesis' cylinder (r = 4 m, 2 × 26 tiles) seen by a NAO v4 top camera with the head level, in
// float (the robot's precision), from a pose near the field centre. The frame is a synthetic YUYV room:
// 16 × 16 px blocks (8 × 8 at 320 × 240) of room-like colours plus per-pixel sensor noise, so that the
// classification branches see realistic, not constant, input. All random inputs use fixed seeds.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "reorient/features/room_awareness/background_model.hpp"
#include "reorient/features/room_awareness/colour_histogram.hpp"
#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/distances.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/image_view.hpp"
#include "reorient/features/room_awareness/tile_projection.hpp"
#include "reorient/features/room_awareness/twin_likelihood.hpp"
#include "reorient/features/room_awareness/view_filter.hpp"
#include "reorient/features/room_awareness/view_particle.hpp"
#include "reorient/geometry/pinhole_camera.hpp"
#include "reorient/symmetry/symmetry_group.hpp"

namespace {

using namespace reorient;

using Histogram = ColourHistogram<float>;

/// A synthetic YUYV frame of a room: blocks of wall, floor-trim and poster colours with sensor noise.
std::vector<std::uint8_t> yuyv_room(int width, int height, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> luma(0.0f, 45.0f), chroma(0.0f, 22.0f), noise_y(0.0f, 6.0f), noise_c(0.0f, 3.0f);
  const int block = width >= 640 ? 16 : 8;
  const int bw = (width + block - 1) / block, bh = (height + block - 1) / block;
  struct Base {
    float y, cb, cr;
  };
  std::vector<Base> base(static_cast<std::size_t>(bw * bh));
  for (auto& b : base) b = {128.0f + luma(rng), 128.0f + chroma(rng), 128.0f + chroma(rng)};
  const auto clamp8 = [](float v) { return static_cast<std::uint8_t>(std::min(255.0f, std::max(0.0f, v + 0.5f))); };
  std::vector<std::uint8_t> out(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 2);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; c += 2) {
      const Base& b = base[static_cast<std::size_t>((r / block) * bw + c / block)];
      std::uint8_t* o = &out[(static_cast<std::size_t>(r) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c)) * 2];
      o[0] = clamp8(b.y + noise_y(rng));
      o[1] = clamp8(b.cb + noise_c(rng));
      o[2] = clamp8(b.y + noise_y(rng));
      o[3] = clamp8(b.cr + noise_c(rng));
    }
  return out;
}

/// The NAO scene of tests/room_awareness/perception_test.cpp at a given resolution.
struct Scene {
  explicit Scene(int width)
      : height(width * 3 / 4),
        camera(PinholeCamera<float>::nao_v4(width, height)),
        frame(yuyv_room(width, height)),
        image(frame.data(), width, height, 2 * static_cast<std::ptrdiff_t>(width), PixelFormat::yuyv) {}
  int height;
  Cylinder<float> cylinder{};
  PinholeCamera<float> camera;
  CameraExtrinsics<float> extrinsics = CameraExtrinsics<float>::nao_top_camera();
  Pose2<float> pose{0.3f, -0.2f, 0.05f};
  std::vector<std::uint8_t> frame;
  ImageView image;
};

/// perceive(): projection of all 52 tiles and the histograms of the visible ones. Args: width, step.
void BM_Perceive(benchmark::State& state) {
  const Scene s(static_cast<int>(state.range(0)));
  PerceptionParams<float> params;
  params.histogram.step = static_cast<int>(state.range(1));
  Perception<float> out;
  out.reserve(s.cylinder.tiles());
  for (auto _ : state) {
    perceive(s.image, s.cylinder, s.pose, s.extrinsics, s.camera, params, out);
    benchmark::DoNotOptimize(out.tiles.data());
    benchmark::ClobberMemory();
  }
  long samples = 0;
  for (int n : out.samples) samples += n;
  state.counters["tiles"] = static_cast<double>(out.tiles.size());
  state.counters["samples"] = static_cast<double>(samples);
  state.SetItemsProcessed(state.iterations() * samples);  // classified pixels per second
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(s.frame.size()));
}
/// Floor: one read of the frame — the sum of all bytes of every row the sampling grid touches (all rows for
/// step 1, every step-th row otherwise: on a touched row perceive reads every cache line). Perceive reads
/// only the visible tiles' part of these rows, so this is a reference rather than a strict lower bound.
void BM_PerceiveBaseline(benchmark::State& state) {
  const Scene s(static_cast<int>(state.range(0)));
  const int step = static_cast<int>(state.range(1));
  const std::size_t row_bytes = static_cast<std::size_t>(s.image.stride());
  for (auto _ : state) {
    std::uint64_t sum = 0;
    for (int r = 0; r < s.height; r += step) {
      const std::uint8_t* p = s.image.row(r);
      for (std::size_t i = 0; i < row_bytes; ++i) sum += p[i];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(s.frame.size()));
}
BENCHMARK(BM_Perceive)->Args({640, 1})->Args({640, 2})->Args({320, 1})->Args({320, 2})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PerceiveBaseline)
    ->Args({640, 1})
    ->Args({640, 2})
    ->Args({320, 1})
    ->Args({320, 2})
    ->Unit(benchmark::kMicrosecond);

/// N pixels (Y, Cb, Cr as stored, 0…255) taken in scan order from the 640 × 480 room frame.
struct Pixels {
  explicit Pixels(int n) {
    const auto frame = yuyv_room(640, 480);
    for (int i = 0; i < n; ++i) {
      const std::size_t pair = static_cast<std::size_t>(i / 2) % (frame.size() / 4);
      const std::uint8_t* p = &frame[4 * pair];
      y.push_back(p[(i & 1) * 2]);
      cb.push_back(p[1]);
      cr.push_back(p[3]);
    }
  }
  std::vector<std::uint8_t> y, cb, cr;
};

/// colour_bin() on N pixels, centred as count_span does; the bins are summed so nothing is dropped.
void BM_ColourBin(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Pixels px(n);
  const ColourBinThresholds t{};
  for (auto _ : state) {
    int sum = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) sum += colour_bin(px.y[i] - 128, px.cb[i] - 128, px.cr[i] - 128, t);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
/// Floor: the same loop with only the three loads and a sum.
void BM_ColourBinBaseline(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Pixels px(n);
  for (auto _ : state) {
    int sum = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) sum += px.y[i] + px.cb[i] + px.cr[i];
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_ColourBin)->Arg(1 << 10)->Arg(1 << 16);
BENCHMARK(BM_ColourBinBaseline)->Arg(1 << 10)->Arg(1 << 16);

// ---------------------------------------------------------------------------------------------------------
// View filter

Histogram random_histogram(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(1e-9f, 1.0f);
  Histogram h;
  for (int b = 0; b < kColourBins; ++b) h[b] = -std::log(u(rng));
  return h / h.sum();
}
Histogram noisy(const Histogram& h, float sigma, std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, sigma);
  Histogram out = h;
  for (int b = 0; b < kColourBins; ++b) out[b] = std::max(0.0f, out[b] + n(rng));
  return out / out.sum();
}

constexpr int kPerceivedColumns = 5;  // 5 columns × 2 rows = 10 tiles: the 8–12 a NAO frame perceives at 4 m
constexpr int kFrames = 32;           // frames of a head sweep, cycled through

/// A trained room (every tile seen, window 50) and a head sweep of frames: camera motion, the view centre
/// tile of the estimate's camera, and the perceived tiles around it (noisy model histograms; the estimate
/// is right, so labels and content agree).
struct FilterScene {
  FilterScene() : model(cylinder.tiles(), 50) {
    std::mt19937 rng(11);
    for (int t = 0; t < cylinder.tiles(); ++t) {
      const Histogram h = random_histogram(rng);
      for (int k = 0; k < 50; ++k) model.update(t, noisy(h, 0.01f, rng));
    }
    const Pose2<float> robot(0.3f, -0.2f, 0.05f);
    const auto head = [](int k) { return 1.2f * std::sin(0.2f * static_cast<float>(k)); };
    for (int k = 0; k < kFrames; ++k) {
      Frame f;
      f.motion = {camera_view(robot, head(k - 1), 0.0f), camera_view(robot, head(k), 0.0f)};
      const auto view = expected_view_point(cylinder, f.motion.current);
      f.center_tile = cylinder.tile_at(view->theta, clamp_to_band(cylinder, view->z));
      const int column = cylinder.column_of(f.center_tile);
      for (int r = 0; r < cylinder.rows(); ++r)
        for (int dc = -kPerceivedColumns / 2; dc <= kPerceivedColumns / 2; ++dc) {
          const int t = cylinder.tile(r, column + dc);
          f.perceived.emplace_back(t, noisy(model.mean(t), 0.02f, rng));
        }
      std::sort(f.perceived.begin(), f.perceived.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      frames.push_back(std::move(f));
    }
  }
  struct Frame {
    CameraMotion<float> motion;
    int center_tile{0};
    PerceivedTiles<float> perceived;
  };
  Cylinder<float> cylinder{};
  BackgroundModel<float> model;
  SymmetryGroup<float> group{2, Eigen::Vector2f::Zero()};
  std::vector<Frame> frames;
};

ViewDistanceKind kind_of(std::int64_t arg) {
  return arg == 0 ? ViewDistanceKind::ssd : arg == 1 ? ViewDistanceKind::chi2 : ViewDistanceKind::patch;
}

/// One ViewDirectionFilter cycle as RoomAwareness::update runs it (twin-aware F^R motion with the field's
/// 2-fold group, the distance table, weighting, partial resampling and injection), 100 particles.
/// Arg: distance kind 0 ssd, 1 chi2, 2 patch.
void BM_ViewFilterCycle(benchmark::State& state) {
  const FilterScene s;
  ViewFilterParams<float> params;
  params.distance.kind = kind_of(state.range(0));
  ViewDirectionFilter<float> filter(s.cylinder, params);
  std::mt19937 rng(20121212);
  for (int k = 0; k < kFrames; ++k) {  // warm: converged particles, buffers sized
    const auto& f = s.frames[static_cast<std::size_t>(k)];
    filter.update(f.motion, s.model, f.perceived, f.center_tile, rng, &s.group);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& f = s.frames[k];
    filter.update(f.motion, s.model, f.perceived, f.center_tile, rng, &s.group);
    benchmark::DoNotOptimize(filter.particles().data());
    k = (k + 1) % s.frames.size();
  }
  state.SetItemsProcessed(state.iterations() * filter.size());  // particles per second
}

/// The (model tile, perceived index) pairs whose histogram distance one cycle evaluates, exactly as
/// view_distances → shifted_patch_distance enumerate them: a pair is evaluated when the shifted row exists
/// and the model tile has been seen (every tile here).
///  - ssd, chi2 (column-only): one patch distance per column, both rows share it: columns × P evaluations,
///    all matched with a row shift of 0 — 26 × 10 = 260 per cycle.
///  - patch: one per tile (52): the 26 candidates in the view centre's row shift by 0 rows (P = 10 matched),
///    the 26 in the other row by ±1, which keeps only the 5 perceived tiles of one row on the band:
///    26 × 10 + 26 × 5 = 390 per cycle.
/// The motion update, weighting and resampling evaluate no histogram distance.
std::vector<std::pair<int, int>> evaluated_pairs(const Cylinder<float>& cyl, const BackgroundModel<float>& model,
                                                 const PerceivedTiles<float>& perceived, int center, ViewDistanceKind kind) {
  std::vector<std::pair<int, int>> pairs;
  const int vrow = cyl.row_of(center), vcol = cyl.column_of(center);
  const auto add = [&](int drow, int dcol) {
    for (std::size_t i = 0; i < perceived.size(); ++i) {
      const int row = cyl.row_of(perceived[i].first) + drow;
      if (row < 0 || row >= cyl.rows()) continue;
      const int t = cyl.tile(row, cyl.column_of(perceived[i].first) + dcol);
      if (model.seen(t)) pairs.emplace_back(t, static_cast<int>(i));
    }
  };
  if (kind == ViewDistanceKind::patch)
    for (int t = 0; t < cyl.tiles(); ++t) add(cyl.row_of(t) - vrow, cyl.column_of(t) - vcol);
  else
    for (int c = 0; c < cyl.columns(); ++c) add(0, c - vcol);
  return pairs;
}

/// Floor: the same number of histogram distances (SSD for ssd and patch, χ² for chi2) on the same pairs, as
/// a plain loop over precomputed 14-float arrays.
void BM_ViewFilterCycleBaseline(benchmark::State& state) {
  const FilterScene s;
  const ViewDistanceKind kind = kind_of(state.range(0));
  const auto& f = s.frames.front();
  const auto pairs = evaluated_pairs(s.cylinder, s.model, f.perceived, f.center_tile, kind);
  std::vector<std::array<float, kColourBins>> model(static_cast<std::size_t>(s.cylinder.tiles())), seen(f.perceived.size());
  for (int t = 0; t < s.cylinder.tiles(); ++t)
    for (int b = 0; b < kColourBins; ++b) model[static_cast<std::size_t>(t)][static_cast<std::size_t>(b)] = s.model.mean(t)[b];
  for (std::size_t i = 0; i < seen.size(); ++i)
    for (int b = 0; b < kColourBins; ++b) seen[i][static_cast<std::size_t>(b)] = f.perceived[i].second[b];
  const bool chi2 = kind == ViewDistanceKind::chi2;
  for (auto _ : state) {
    float total = 0;
    for (const auto& [t, i] : pairs) {
      const float* m = model[static_cast<std::size_t>(t)].data();
      const float* h = seen[static_cast<std::size_t>(i)].data();
      float d = 0;
      if (chi2) {
        for (int b = 0; b < kColourBins; ++b) {
          const float sum = m[b] + h[b], diff = m[b] - h[b];
          if (sum > 0) d += diff * diff / sum;
        }
        d *= 0.5f;
      } else {
        for (int b = 0; b < kColourBins; ++b) d += (m[b] - h[b]) * (m[b] - h[b]);
      }
      total += d;
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["distances"] = static_cast<double>(pairs.size());
  state.SetItemsProcessed(state.iterations() * 100);  // per particle of the cycle it stands for
}
BENCHMARK(BM_ViewFilterCycle)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_ViewFilterCycleBaseline)->Arg(0)->Arg(1)->Arg(2);

/// One frame of the twin likelihood (twin_likelihood.hpp) on the filter scene's frames (every tile
/// trained, 10 perceived), n = 2; compare with BM_ViewFilterCycle/0, the view filter's cycle on the same
/// frames, in the same run.
void BM_TwinLikelihoodFrame(benchmark::State& state) {
  const FilterScene s;
  TwinLikelihood<float> likelihood(TwinLikelihoodParams<float>{}, 2);
  std::size_t k = 0;
  for (auto _ : state) {
    likelihood.observe(s.cylinder, s.model, s.frames[k].perceived);
    benchmark::DoNotOptimize(likelihood.log_ratios().data());
    k = (k + 1) % s.frames.size();
  }
}
/// Floor: the per-pair arithmetic of one frame — a squared distance and a log1p for every (perceived,
/// model tile) pair, P × 52 — as a plain loop over precomputed 14-float arrays.
void BM_TwinLikelihoodFrameBaseline(benchmark::State& state) {
  const FilterScene s;
  const auto& f = s.frames.front();
  std::vector<std::array<float, kColourBins>> model(static_cast<std::size_t>(s.cylinder.tiles())), seen(f.perceived.size());
  for (int t = 0; t < s.cylinder.tiles(); ++t)
    for (int b = 0; b < kColourBins; ++b) model[static_cast<std::size_t>(t)][static_cast<std::size_t>(b)] = s.model.mean(t)[b];
  for (std::size_t i = 0; i < seen.size(); ++i)
    for (int b = 0; b < kColourBins; ++b) seen[i][static_cast<std::size_t>(b)] = f.perceived[i].second[b];
  for (auto _ : state) {
    float total = 0;
    for (const auto& h : seen)
      for (const auto& m : model) {
        float d = 0;
        for (int b = 0; b < kColourBins; ++b) d += (m[static_cast<std::size_t>(b)] - h[static_cast<std::size_t>(b)]) *
                                                   (m[static_cast<std::size_t>(b)] - h[static_cast<std::size_t>(b)]);
        total += std::log1p(d * 25.0f);
      }
    benchmark::DoNotOptimize(total);
  }
}
BENCHMARK(BM_TwinLikelihoodFrame);
BENCHMARK(BM_TwinLikelihoodFrameBaseline);

// ---------------------------------------------------------------------------------------------------------
// Background model

/// The perceived tiles of the 640 × 480 frame (step 1).
PerceivedTiles<float> perceived_frame() {
  const Scene s(640);
  Perception<float> out;
  perceive(s.image, s.cylinder, s.pose, s.extrinsics, s.camera, PerceptionParams<float>{}, out);
  return out.tiles;
}

/// Learning one frame: BackgroundModel::update of every perceived tile, in the steady state (each tile seen
/// a full window, so eq. 3.16–3.17 run, not the first-sight copy).
void BM_BackgroundUpdate(benchmark::State& state) {
  const auto perceived = perceived_frame();
  BackgroundModel<float> model(52, 50);
  for (int k = 0; k < 50; ++k)
    for (const auto& [t, h] : perceived) model.update(t, h);
  for (auto _ : state) {
    for (const auto& [t, h] : perceived) model.update(t, h);
    benchmark::DoNotOptimize(&model);
    benchmark::ClobberMemory();
  }
  state.counters["tiles"] = static_cast<double>(perceived.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(perceived.size()));
}
/// Floor: copying the same histograms into a per-tile array.
void BM_BackgroundUpdateBaseline(benchmark::State& state) {
  const auto perceived = perceived_frame();
  std::vector<Histogram> store(52, Histogram::Zero());
  for (auto _ : state) {
    for (const auto& [t, h] : perceived) store[static_cast<std::size_t>(t)] = h;
    benchmark::DoNotOptimize(store.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(perceived.size()));
}
BENCHMARK(BM_BackgroundUpdate);
BENCHMARK(BM_BackgroundUpdateBaseline);

}  // namespace
