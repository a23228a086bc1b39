#include "tests/test_support.h"

#include "core/pipeline/pipeline.h"
#include "core/sources/source_factory.h"

#include <atomic>
#include <random>

#include <unistd.h>

namespace opensf::test {

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          (tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path realDataDir(const std::string& sub) {
  const std::filesystem::path dir = std::filesystem::path(OPENSF_SHARED_DIR) / "data" / "real" / sub;
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) ? dir : std::filesystem::path();
}

cv::Mat1w boxDepth(int width, int height, std::uint16_t background_mm, cv::Rect box, std::uint16_t box_mm) {
  cv::Mat1w depth(height, width, background_mm);
  depth(box & cv::Rect(0, 0, width, height)).setTo(box_mm);
  return depth;
}

Segmenter segmenterWithEmptyBackground(const CameraIntrinsics& camera, UserSegment& segment) {
  Segmenter segmenter{Segmenter::Params{}};
  segmenter.process(cv::Mat1w(camera.height, camera.width, std::uint16_t{0}), camera, segment);
  return segmenter;
}

void runPipeline(const std::string& source, const ParamSet& params,
                 const std::function<bool(const FrameResult&)>& after_frame) {
  auto input = openSource(source, params);
  Pipeline pipeline(params, input->info().intrinsics);
  Frame frame;
  FrameResult r;
  while (input->read(frame)) {
    pipeline.process(frame, r);
    if (!after_frame(r)) return;
  }
}

}  // namespace opensf::test
