#pragma once
// What the workbench's hover lines say about one pixel, as pure functions of
// a FrameResult (and the parameters the panel reads), so they can be tested
// without a window: the Segmentation panel's "why is this pixel in or out",
// the Geodesic panel's distance, the Depth panel's reading and 3D point.
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/pipeline/frame_result.h"

namespace opensf {

// The segmenter's decisions for one pixel, in its order: no reading, then the
// background test (or, with background method none, the far range and depth
// edges), then erosion + median, then the contours, then which user.
enum class SegmentationVerdict {
  InTrackedUser,        // foreground, inside the tracked user's contour
  InTrackedUserFilled,  // a hole inside the tracked user's contour, filled
  OutNoReading,         // depth 0
  OutBackground,        // method none: floor, far range or a depth edge
  OutBelowThreshold,    // |depth - background| <= segmentation.threshold
  OutRemovedByFilter,   // passed the threshold, removed by erosion / median
  OutSmallContour,      // foreground, but in no person-sized contour
  OutOtherUser,         // in another user's contour
};

struct SegmentationPixelInfo {
  SegmentationVerdict verdict = SegmentationVerdict::OutNoReading;
  bool in = false;
  int depth_mm = 0;
  int background_mm = -1;  // -1: no background model (method none)
  int user = 0;            // the user map's id here, 0 = nobody
  std::string text;        // one line for the hover: "in: ..." or "out: ..."
};

// `p` is an input pixel inside the frame; `threshold_m` the
// segmentation.threshold the frame was processed with.
SegmentationPixelInfo explainSegmentationPixel(const FrameResult& r, cv::Point p, double threshold_m);

struct GeodesicPixelInfo {
  cv::Point working{0, 0};
  cv::Point input{0, 0};          // working * step
  std::optional<float> distance;  // metres; none: not on the body or not reached
  bool island = false;
  int patch = -1;                 // iso-patch label, -1 none
  std::string text;
};

// The iso-patch label of working pixel (x, y): the patches live on their own
// (resized) grid, sampled nearest-neighbour from the working grid.
int isoPatchAt(const FeatureSet& features, const GeodesicMap& map, int x, int y);

// `working` is a pixel of the geodesic map's working grid (inside it; the
// map must be valid()).
GeodesicPixelInfo explainGeodesicPixel(const FrameResult& r, cv::Point working);

struct DepthPixelInfo {
  cv::Point pixel{0, 0};
  int depth_mm = 0;                      // 0: no reading
  std::optional<Eigen::Vector3f> point;  // camera space, metres, when there is a reading
  std::string text;
};

DepthPixelInfo explainDepthPixel(const FrameResult& r, cv::Point p);

}  // namespace opensf
