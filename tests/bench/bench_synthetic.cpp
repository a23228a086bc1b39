// The synthetic scene: one 640x480 frame (render, sensor model, ground truth)
// must cost at most a few milliseconds on one core.
#include <benchmark/benchmark.h>

#include "core/synthetic/synthetic_source.h"

namespace {

void renderFrames(benchmark::State& state, const opensf::SyntheticParams& params) {
  auto source = opensf::openSyntheticSource("synthetic:demo", params);
  opensf::Frame frame;
  std::int64_t index = 100;  // the person in view
  for (auto _ : state) {
    source->render(index, frame);
    benchmark::DoNotOptimize(frame.depth.data);
    if (++index >= 400) index = 100;
  }
}

void BM_SyntheticFrame640(benchmark::State& state) { renderFrames(state, {}); }
BENCHMARK(BM_SyntheticFrame640)->Unit(benchmark::kMillisecond);

void BM_SyntheticFrame640TwoPeople(benchmark::State& state) {
  opensf::SyntheticParams params;
  params.second_person = true;
  renderFrames(state, params);
}
BENCHMARK(BM_SyntheticFrame640TwoPeople)->Unit(benchmark::kMillisecond);

void BM_SyntheticFrame320(benchmark::State& state) {
  opensf::SyntheticParams params;
  params.resolution = "320x240";
  renderFrames(state, params);
}
BENCHMARK(BM_SyntheticFrame320)->Unit(benchmark::kMillisecond);

}  // namespace
