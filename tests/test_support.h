#pragma once
// Shared helpers for the tests: temporary folders, the real frames in
// ../shared (skipped with a reason when absent), small synthetic depth images.
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/pipeline/frame_result.h"
#include "core/pipeline/param_set.h"
#include "core/segmentation/segmenter.h"

namespace opensf::test {

// A fresh empty folder under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "opensf");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// ../shared/data/real/<sub>, or empty when ../shared is not beside the clone.
std::filesystem::path realDataDir(const std::string& sub);

// A depth image (mm) with a constant background and a box of `box_mm` depth.
cv::Mat1w boxDepth(int width, int height, std::uint16_t background_mm, cv::Rect box, std::uint16_t box_mm);

// A segmenter (default parameters) for the real frames, which are
// background-removed: it has seen an all-zero frame of the camera's size as
// the background, so every valid pixel of the next frame is foreground.
// `segment` is that first frame's output.
Segmenter segmenterWithEmptyBackground(const CameraIntrinsics& camera, UserSegment& segment);

// Opens `source` with `params` and runs the whole pipeline on it, frame by
// frame, calling `after_frame` with each result until it returns false or
// the source ends.
void runPipeline(const std::string& source, const ParamSet& params,
                 const std::function<bool(const FrameResult&)>& after_frame);

}  // namespace opensf::test

// Skips the current test when the real frames are not available.
#define OPENSF_REQUIRE_REAL_DATA(dir, sub)                                                      \
  const std::filesystem::path dir = ::opensf::test::realDataDir(sub);                           \
  if (dir.empty())                                                                              \
  GTEST_SKIP() << "needs ../shared/data/real/" << (sub)                                         \
               << " beside the clone (the real Kinect frames); not present here"
