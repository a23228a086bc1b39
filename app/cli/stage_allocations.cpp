#include "cli/stage_allocations.h"

#include "cli/allocation_counter.h"

namespace opensf::cli {

StageAllocations::StageAllocations(const ParamSet& params, const CameraIntrinsics& camera)
    : camera_(camera),
      segmenter_({params.background, params.segmentation}),
      geodesic_({params.geodesic}),
      detector_(params.features),
      tracker_(params.tracking) {}

std::array<std::uint64_t, 4> StageAllocations::process(const cv::Mat1w& depth) {
  if (!depth.empty() && (depth.cols != camera_.width || depth.rows != camera_.height))
    camera_ = camera_.scaled(depth.cols, depth.rows);
  std::array<std::uint64_t, 4> counts{};
  std::uint64_t before = threadAllocations();
  const auto lap = [&](std::size_t k) {
    const std::uint64_t now = threadAllocations();
    counts[k] = now - before;
    before = now;
  };
  segmenter_.process(depth, camera_, segment_);
  lap(0);
  geodesic_.process(depth, segment_.user_mask, segment_.user_box, segment_.centroid, camera_, map_);
  lap(1);
  detector_.process(map_, features_);
  lap(2);
  tracker_.process(features_, camera_, tracks_);
  lap(3);
  return counts;
}

}  // namespace opensf::cli
