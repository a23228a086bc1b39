// Micro-benchmarks of frame I/O: decoding and encoding one 640x480 depth PNG.
#include <benchmark/benchmark.h>

#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/depth_png.h"

namespace {

cv::Mat1w sampleDepth() {
  cv::Mat1w depth(480, 640, std::uint16_t{0});
  cv::ellipse(depth, {320, 240}, {90, 200}, 0, 0, 360, cv::Scalar(2000), cv::FILLED);
  return depth;
}

void BM_DecodeDepthPng(benchmark::State& state) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", sampleDepth(), bytes, {cv::IMWRITE_PNG_COMPRESSION, 1});
  for (auto _ : state) benchmark::DoNotOptimize(opensf::decodeDepthPng(bytes, "bench"));
}
BENCHMARK(BM_DecodeDepthPng)->Unit(benchmark::kMillisecond);

}  // namespace
