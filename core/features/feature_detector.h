#pragma once
// Feature points: the geodesic extrema of the body. The geodesic map is
// resized to features.iso_patch_resizing and cut into iso-patches (connected
// regions of one features.iso_patch_width band); a patch touching a higher
// band is not a tip and is dropped; each remaining patch gives its farthest
// pixel, which then climbs the working-resolution map to a local maximum.
// Duplicates are merged and a feature close (3D and geodesically) to a
// farther one is suppressed. The torso is the 3D point at the centroid.
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/features/feature_params.h"
#include "core/features/geodesic_map.h"
#include "core/features/protrusion_finder.h"

namespace opensf {

// Where a feature point came from.
enum class FeatureSource {
  Extremum,    // a local maximum of the geodesic map (an iso-patch's tip)
  Protrusion,  // a protrusion's tip (ProtrusionFinder): a hand in front of the body
};

struct FeaturePoint {
  cv::Point2f pixel;          // input image pixel
  cv::Point working;          // pixel on the geodesic map's working grid
  Eigen::Vector3f position{0, 0, 0};  // camera-space metres
  float geodesic = 0;         // metres from the centre along the body
  int path_begin = 0;         // into FeatureSet::paths: working pixels, feature first, centre last
  int path_length = 0;
  FeatureSource source = FeatureSource::Extremum;
};

struct FeatureSet {
  bool has_torso = false;
  Eigen::Vector3f torso{0, 0, 0};  // camera-space metres
  cv::Point2f torso_pixel{0, 0};
  std::vector<FeaturePoint> points;  // farthest first
  std::vector<cv::Point> paths;      // all paths, flat (no allocation per feature)
  cv::Mat1i patches;  // iso-patch label per resized pixel (-1 none); for the panels
  int patch_count = 0;
  int tip_patches = 0;  // patches with no higher neighbour (one candidate each)
};

class FeatureDetector {
 public:
  using Params = FeatureParams;

  FeatureDetector() = default;
  explicit FeatureDetector(const Params& params) : params_(params) {}
  void setParams(const Params& params) { params_ = params; }

  void process(const GeodesicMap& map, FeatureSet& out);

 private:
  cv::Point climb(const GeodesicMap& map, cv::Point start) const;
  bool nearBorder(const GeodesicMap& map, cv::Point working) const;
  // The feature point at working pixel p; tracePath appends its way to the
  // centre to path_points_.
  static FeaturePoint pointOn(const GeodesicMap& map, cv::Point p, FeatureSource source);
  void tracePath(const GeodesicMap& map, FeaturePoint& f);
  // Whether `farther`'s way to the centre passes within `within` metres of
  // `position`, at path points beyond half of `geodesic` from the centre
  // that `counts` accepts.
  template <class Counts>
  bool pathPassesNear(const GeodesicMap& map, const FeaturePoint& farther, const Eigen::Vector3f& position,
                      float geodesic, float within, Counts counts) const {
    for (int k = 0; k < farther.path_length; ++k) {
      const cv::Point q = path_points_[static_cast<std::size_t>(farther.path_begin + k)];
      if (map.distanceAt(q.x, q.y) > 0.5f * geodesic && (map.pointAt(q.x, q.y) - position).norm() < within &&
          counts(q))
        return true;
    }
    return false;
  }
  void addProtrusions(const GeodesicMap& map, FeatureSet& out);

  Params params_;
  cv::Mat1f resized_;
  cv::Mat1f smoothed_;
  cv::Mat1i bands_;              // padded by one cell (-1), and one row more below (the SIMD neighbour loads)
  cv::Mat1f smoothed_padded_;    // smoothed_ on the same padded grid (border unset)
  std::vector<int> labels_;      // patch per padded cell
  std::vector<int> source_x_;    // the resize's source column per column
  std::vector<int> stack_;
  struct Tip {
    float distance;
    cv::Point pixel;  // resized grid
  };
  std::vector<Tip> tips_;
  std::vector<FeaturePoint> candidates_;
  std::vector<cv::Point> path_points_;
  ProtrusionFinder protrusions_;
  std::vector<cv::Point> protrusion_tips_;
};

}  // namespace opensf
