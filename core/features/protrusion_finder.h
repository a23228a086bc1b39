#pragma once
// Hands in front of the body as feature points. Where an arm lies on the
// chest (crossed arms) or swings against the hip, the geodesic graph takes
// the short cut across the touching surfaces and the hand is no geodesic
// extremum. It is still a protrusion toward the camera: a part of the body
// clearly nearer than the surface around it. On the working grid, the
// surface around a cell is the depth closing (the farthest body depth,
// then the nearest of those, over a square of features.protrusion_window
// metres): a part narrower than the window in every direction is bridged by
// the surface behind it. Cells at least features.protrusion_margin in front
// of that surface form protrusions (8-connected); in each, the local maxima
// of the geodesic map at least features.protrusion_min_geodesic from the
// centre are its tips (farthest first, none within features.suppress_radius
// of a farther one). The FeatureDetector adds the tips no extremum lies near.
#include <vector>

#include <opencv2/core.hpp>

#include "core/features/feature_params.h"
#include "core/features/geodesic_map.h"
#include "core/util/square_morphology.h"

namespace opensf {

class ProtrusionFinder {
 public:
  // Working pixels of the protrusions' tips, farthest along the body first.
  void find(const GeodesicMap& map, const FeatureParams& params, std::vector<cv::Point>& tips);

  // Per working pixel: metres in front of the surface around it (0 off the
  // body); valid after find(), for tests and panels.
  const cv::Mat1f& protrusion() const { return protrusion_; }
  // Per working pixel: its protrusion's label, -1 none.
  const cv::Mat1i& component() const { return component_; }

 private:
  cv::Mat1f depth_;               // working grid, metres; 0 off the body
  SquareMorphology morphology_;  // the closing's passes, on its own buffers
  cv::Mat1f dilated_;
  cv::Mat1f surface_;
  cv::Mat1f protrusion_;
  cv::Mat1i component_;  // protrusion label per cell, -1 none
  std::vector<int> stack_;
  struct Tip {
    float geodesic;
    cv::Point pixel;
  };
  std::vector<Tip> candidates_;
};

}  // namespace opensf
