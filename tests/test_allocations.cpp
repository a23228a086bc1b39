// Issue #5: no heap allocation per frame in steady state, segmentation
// through feature tracking. This binary counts with the opensf CLI's counter
// (app/cli/allocation_counter.cpp): an interposed malloc in plain builds, the
// sanitizer's allocator hook under ASan (so ./dev test runs it), so operator
// new and OpenCV's buffers are both counted. It counts allocations, it times
// nothing.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/allocation_counter.h"
#include "cli/stage_allocations.h"
#include "core/io/depth_png.h"
#include "core/pipeline/param_set.h"
#include "core/pipeline/pipeline.h"
#include "core/sources/source_factory.h"
#include "core/util/square_morphology.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

// StageAllocations::process's stages, in its order.
constexpr std::array<const char*, 4> kStages = {"segmentation", "geodesic map", "features", "tracking"};

// Plays `frames` `rounds` times; the first `warmup` rounds are not counted.
// Returns the allocations per stage over the counted rounds.
std::array<std::uint64_t, 4> countSteadyState(cli::StageAllocations& stages, const std::vector<cv::Mat1w>& frames,
                                              int warmup, int rounds, int* frames_with_user = nullptr) {
  std::array<std::uint64_t, 4> total{};
  for (int round = 0; round < rounds; ++round)
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const auto counts = stages.process(frames[i]);
      if (round < warmup) continue;
      for (std::size_t k = 0; k < 4; ++k) {
        if (counts[k] > 0 && total[k] == 0)
          ADD_FAILURE() << kStages[k] << " allocated on frame " << i << " of round " << round;
        total[k] += counts[k];
      }
      if (frames_with_user) *frames_with_user += stages.segment().user_pixels > 0;
    }
  return total;
}

void expectNoAllocations(const std::array<std::uint64_t, 4>& counts) {
  for (std::size_t k = 0; k < counts.size(); ++k) EXPECT_EQ(counts[k], 0u) << kStages[k];
}

#define OPENSF_REQUIRE_COUNTING()                                                                        \
  if (!cli::allocationCountingEnabled())                                                                 \
  GTEST_SKIP() << "allocations are not counted in this build (no glibc malloc to interpose, no sanitizer hook)"

TEST(SteadyState, CountingSeesOpenCvAndOperatorNew) {
  OPENSF_REQUIRE_COUNTING();
  const std::uint64_t before = cli::threadAllocations();
  cv::Mat1b image(480, 640);
  auto* boxed = new int(1);
  delete boxed;
  EXPECT_GE(cli::threadAllocations() - before, 2u);
}

TEST(SteadyState, RealFramesAllocateNothing) {
  OPENSF_REQUIRE_COUNTING();
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  std::vector<cv::Mat1w> frames;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".png") frames.push_back(readDepthPng(entry.path()));
  ASSERT_FALSE(frames.empty());
  const CameraIntrinsics camera = CameraIntrinsics::kinectV1(640, 480);
  for (const std::string method : {"first", "none"}) {
    SCOPED_TRACE("background.method " + method);
    ParamSet params;
    params.background.method = method;
    cli::StageAllocations stages(params, camera);
    stages.process(cv::Mat1w(480, 640, std::uint16_t{0}));  // background-removed frames: an empty background
    int with_user = 0;
    const auto counts = countSteadyState(stages, frames, 20, 30, &with_user);
    EXPECT_GT(with_user, 0);
    expectNoAllocations(counts);
  }
}

// A clip played twice: the second pass sees no buffer size the first did not.
void expectClipAllocatesNothing(const std::string& clip, const ParamSet& params) {
  const auto source = openSource(clip, params);
  std::vector<cv::Mat1w> frames;
  Frame frame;
  while (source->read(frame)) frames.push_back(frame.depth.clone());
  ASSERT_GT(frames.size(), 100u);
  cli::StageAllocations stages(params, source->info().intrinsics);
  int with_user = 0;
  const auto counts = countSteadyState(stages, frames, 1, 2, &with_user);
  EXPECT_GT(with_user, 100);
  expectNoAllocations(counts);
}

TEST(SteadyState, SyntheticClipAllocatesNothing) {
  OPENSF_REQUIRE_COUNTING();
  expectClipAllocatesNothing("synthetic:wave_right", ParamSet{});
}

// features.protrusions adds a closing on the working grid per frame (its
// own running max/min: cv::dilate/erode allocate on every call).
TEST(SteadyState, ProtrusionsAllocateNothing) {
  OPENSF_REQUIRE_COUNTING();
  ParamSet params;
  params.features.protrusions = true;
  expectClipAllocatesNothing("synthetic:cross_arms", params);
}

// The protrusions' window follows the person's depth: one who comes nearer
// than ever before widens it, and that must not allocate either
// (ProtrusionFinder reserves for its largest window).
TEST(SteadyState, AWiderClosingWindowAllocatesNothingOnceReserved) {
  OPENSF_REQUIRE_COUNTING();
  const cv::Mat1f grid(120, 160, 1.0f);
  cv::Mat1f out;
  SquareMorphology morphology;
  morphology.reserve(grid.cols, grid.rows, 31);
  morphology.dilate(grid, out, 1, 0.0f);  // the grid's size seen once
  const std::uint64_t before = cli::threadAllocations();
  for (const int half : {2, 8, 31}) {
    morphology.dilate(grid, out, half, 0.0f);
    morphology.erode(out, out, half, 1e6f);
  }
  EXPECT_EQ(cli::threadAllocations() - before, 0u);
}

}  // namespace
}  // namespace opensf
