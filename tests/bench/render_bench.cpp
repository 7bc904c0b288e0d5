// The SPL field renderer (docs/simulator.md, "Speed"): one frame of the robot in its own half looking
// across the field at 160 × 120, 320 × 240 and 640 × 480, default noise, against writing a frame of the
// same size once (BM_Render/W vs BM_RenderBaseline/W): the ratio is the renderer's cost per pixel in
// units of one store of a pixel.
#include <benchmark/benchmark.h>

#include <cstdint>

#include <opencv2/core.hpp>

#include "reorient/sim/renderer.hpp"
#include "reorient/sim/room.hpp"

namespace {

using namespace reorient;

void BM_RenderBaseline(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), height = width * 3 / 4;
  std::uint32_t k = 0;
  for (auto _ : state) {
    cv::Mat img(height, width, CV_8UC3);
    img.setTo(cv::Scalar(k & 0xffu, 128, 64));
    benchmark::DoNotOptimize(img.data);
    ++k;
  }
}
BENCHMARK(BM_RenderBaseline)->Arg(160)->Arg(320)->Arg(640)->Unit(benchmark::kMicrosecond);

void BM_Render(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0)), height = width * 3 / 4;
  const SplFieldModel<double> field;
  const sim::World w(field, sim::Room::generate(field, 7));
  const auto cam = PinholeCamerad::nao_v4(width, height);
  std::uint32_t k = 0;
  for (auto _ : state) {
    cv::Mat img = sim::render(w, Pose2d(-1.5, -0.5, 0.4), 0.1 * (k % 5), 0.1, cam, CameraMount<double>{},
                              sim::RenderParams{}, k);
    benchmark::DoNotOptimize(img.data);
    ++k;
  }
}
BENCHMARK(BM_Render)->Arg(160)->Arg(320)->Arg(640)->Unit(benchmark::kMicrosecond);

}  // namespace
