// Per-stage benchmarks on the real 640x480 Kinect frames (../shared), one
// frame per iteration cycling through the five single-person frames, after a
// warm-up so the buffers have their steady-state size. The "allocs" counter
// is heap allocations per iteration (global operator new is counted here).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <vector>

#include "core/io/depth_png.h"
#include "core/fitting/skeleton_fitter.h"
#include "core/pipeline/pipeline.h"
#include "core/synthetic/synthetic_source.h"

// The replacement new/delete below pair malloc with free; GCC cannot see the
// replacement when it inlines library code and warns of a mismatch.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {

std::atomic<long long> g_allocations{0};

}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace opensf;

const std::vector<cv::Mat1w>& realFrames() {
  static const std::vector<cv::Mat1w> frames = [] {
    std::vector<cv::Mat1w> out;
    const std::filesystem::path dir = std::filesystem::path(OPENSF_SHARED_DIR) / "data/real/skeltrack";
    for (const char* f : {"depth-data-1028894671.png", "depth-data-1045879925.png", "depth-data-1058893191.png",
                          "depth-data-1070905432.png", "depth-data-1166565565.png"})
      if (std::filesystem::exists(dir / f)) out.push_back(readDepthPng(dir / f));
    return out;
  }();
  return frames;
}

const CameraIntrinsics kCamera = CameraIntrinsics::kinectV1(640, 480);

// Everything a stage needs as input, computed once per frame outside the timing.
struct Prepared {
  std::vector<FrameResult> results;
};

Prepared& prepared(const ParamSet& params) {
  static Prepared p = [&] {
    Prepared out;
    for (const auto& depth : realFrames()) {
      Pipeline pipeline(params, kCamera);
      Frame frame;
      frame.depth = cv::Mat1w(depth.size(), std::uint16_t{0});
      FrameResult r;
      pipeline.process(frame, r);
      frame.depth = depth;
      pipeline.process(frame, r);
      out.results.push_back(r.deepCopy());
    }
    return out;
  }();
  return p;
}

template <class Body>
void runStage(benchmark::State& state, Body&& body) {
  const auto& frames = realFrames();
  if (frames.empty()) {
    state.SkipWithError("needs ../shared/data/real/skeltrack");
    return;
  }
  for (std::size_t i = 0; i < 3 * frames.size(); ++i) body(i % frames.size());  // warm-up
  std::size_t i = 0;
  const long long before = g_allocations.load();
  for (auto _ : state) body(i++ % frames.size());
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(g_allocations.load() - before),
                                                benchmark::Counter::kAvgIterations);
}

ParamSet defaults() { return ParamSet{}; }

void BM_Segmentation(benchmark::State& state) {
  Segmenter seg({defaults().background, defaults().segmentation});
  UserSegment out;
  seg.process(cv::Mat1w(480, 640, std::uint16_t{0}), kCamera, out);  // the empty background
  runStage(state, [&](std::size_t k) { seg.process(realFrames()[k], kCamera, out); });
}
BENCHMARK(BM_Segmentation)->Unit(benchmark::kMillisecond);

void geodesicBench(benchmark::State& state, GeodesicQueue queue) {
  GeodesicMapper::Params p{defaults().geodesic, queue};
  p.geodesic.working_width = static_cast<int>(state.range(0));
  GeodesicMapper mapper(p);
  GeodesicMap map;
  const auto& pre = prepared(defaults());
  runStage(state, [&](std::size_t k) {
    const auto& r = pre.results[k];
    mapper.process(r.depth, r.segment.user_mask, r.segment.user_box, r.segment.centroid, kCamera, map);
  });
}
void BM_GeodesicBuckets(benchmark::State& state) { geodesicBench(state, GeodesicQueue::Buckets); }
void BM_GeodesicHeap(benchmark::State& state) { geodesicBench(state, GeodesicQueue::BinaryHeap); }
BENCHMARK(BM_GeodesicBuckets)->Arg(160)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeodesicHeap)->Arg(160)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

void BM_Features(benchmark::State& state) {
  FeatureDetector detector(defaults().features);
  FeatureSet out;
  const auto& pre = prepared(defaults());
  runStage(state, [&](std::size_t k) { detector.process(pre.results[k].geodesic, out); });
}
BENCHMARK(BM_Features)->Unit(benchmark::kMillisecond);

void BM_Tracking(benchmark::State& state) {
  FeatureTracker tracker(defaults().tracking);
  std::vector<Track> out;
  const auto& pre = prepared(defaults());
  // One frame repeated: a steady stream of matched tracks.
  runStage(state, [&](std::size_t) { tracker.process(pre.results[0].features, kCamera, out); });
}
BENCHMARK(BM_Tracking)->Unit(benchmark::kMillisecond);

// Issue 5's target: segmentation, geodesic map, features and tracking (no
// fitting), one frame after the other as Pipeline::process runs them.
void BM_SegmentationToTracking(benchmark::State& state) {
  const ParamSet params = defaults();
  Segmenter seg({params.background, params.segmentation});
  GeodesicMapper mapper({params.geodesic});
  FeatureDetector detector(params.features);
  FeatureTracker tracker(params.tracking);
  UserSegment segment;
  GeodesicMap map;
  FeatureSet features;
  std::vector<Track> tracks;
  seg.process(cv::Mat1w(480, 640, std::uint16_t{0}), kCamera, segment);  // the empty background
  runStage(state, [&](std::size_t k) {
    const cv::Mat1w& depth = realFrames()[k];
    seg.process(depth, kCamera, segment);
    mapper.process(depth, segment.user_mask, segment.user_box, segment.centroid, kCamera, map);
    detector.process(map, features);
    tracker.process(features, kCamera, tracks);
  });
}
BENCHMARK(BM_SegmentationToTracking)->Unit(benchmark::kMillisecond);

// The whole Pipeline::process on the real frames: the four stages above,
// the FrameResult's bookkeeping and the skeleton fitting.
void BM_PipelineRealFrames(benchmark::State& state) {
  Pipeline pipeline(defaults(), kCamera);
  Frame frame;
  frame.depth = cv::Mat1w(480, 640, std::uint16_t{0});
  FrameResult r;
  pipeline.process(frame, r);
  runStage(state, [&](std::size_t k) {
    frame.depth = realFrames()[k];
    pipeline.process(frame, r);
  });
}
BENCHMARK(BM_PipelineRealFrames)->Unit(benchmark::kMillisecond);

// The same pipeline on synthetic frames (needs nothing from ../shared): 100
// frames of the demo with the person in view, rendered once, after the
// empty room as the first (background) frame.
void BM_PipelineSyntheticDemo(benchmark::State& state) {
  static const std::vector<cv::Mat1w> frames = [] {
    std::vector<cv::Mat1w> out;
    auto source = openSyntheticSource("synthetic:demo", {});
    Frame frame;
    source->render(0, frame);  // the empty room
    out.push_back(frame.depth.clone());
    for (std::int64_t i = 150; i < 250; ++i) {
      source->render(i, frame);
      out.push_back(frame.depth.clone());
    }
    return out;
  }();
  Pipeline pipeline(defaults(), kCamera);
  Frame frame;
  FrameResult r;
  frame.depth = frames[0];
  pipeline.process(frame, r);
  const std::size_t n = frames.size() - 1;
  for (std::size_t i = 0; i < 2 * n; ++i) {  // warm-up
    frame.depth = frames[1 + i % n];
    pipeline.process(frame, r);
  }
  std::size_t i = 0;
  const long long before = g_allocations.load();
  for (auto _ : state) {
    frame.depth = frames[1 + i++ % n];
    pipeline.process(frame, r);
  }
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(g_allocations.load() - before),
                                                benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PipelineSyntheticDemo)->Unit(benchmark::kMillisecond);

// The skeleton fitter alone on one fixed synthetic frame (demo, frame 200,
// a person classified): every iteration restores the fitter's state from
// before the frame, so each fits the same frame from the same last pose.
void BM_Fitting(benchmark::State& state) {
  auto source = openSyntheticSource("synthetic:demo", {});
  Pipeline pipeline(defaults(), kCamera);
  SkeletonFitter fitter({defaults().fitting, defaults().classifiers});
  Frame frame;
  FrameResult r;
  SkeletonResult skeleton;
  source->render(0, frame);
  pipeline.process(frame, r);
  for (std::int64_t i = 150; i < 200; ++i) {
    source->render(i, frame);
    pipeline.process(frame, r);
    fitter.process({frame.depth, r.segment, r.geodesic, r.features, r.tracks, kCamera}, skeleton);
  }
  const FitterState before_frame = fitter.saveState();
  source->render(200, frame);
  pipeline.process(frame, r);
  const FitInput in{frame.depth, r.segment, r.geodesic, r.features, r.tracks, kCamera};
  const long long before = g_allocations.load();
  for (auto _ : state) {
    fitter.restoreState(before_frame);
    fitter.process(in, skeleton);
  }
  state.counters["allocs"] = benchmark::Counter(static_cast<double>(g_allocations.load() - before),
                                                benchmark::Counter::kAvgIterations);
  if (!skeleton.fitted) state.SkipWithError("no skeleton fitted on the benchmark frame");
}
BENCHMARK(BM_Fitting)->Unit(benchmark::kMillisecond);

}  // namespace
