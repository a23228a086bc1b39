#pragma once
#include <string>

#include "core/params/param.h"

namespace opensf {

// The Background module: where the background image comes from.
struct BackgroundParams {
  std::string method = "first";

  void visit(const ParamVisitor& v) {
    v({.key = "background.method", .label = "Background model",
       .doc = "first: the first frame is the background (BackgroundFirst); a background pixel "
              "with no reading never masks a valid pixel.",
       .choices = {"first"}, .manual = "BackgroundFirst", .implemented = false},
      &method);
  }
};

// SegmentationBackground: subtract, threshold, erode, median, largest contour.
struct SegmentationParams {
  double threshold = 0.15;
  int eroding_size = 3;
  int median_blur_size = 3;
  int contours_factor = 300;

  void visit(const ParamVisitor& v) {
    v({.key = "segmentation.threshold", .label = "Threshold", .unit = "m",
       .doc = "How far a pixel must be in front of (or behind) the background to be foreground; "
              "higher values leave less noise.",
       .min = 0.005, .max = 2.0, .step = 0.005, .manual = "setThreshold", .implemented = false},
      &threshold);
    v({.key = "segmentation.eroding_size", .label = "Eroding size", .unit = "px",
       .doc = "Size of the erosion window applied after thresholding to remove noise (0 = off).",
       .min = 0, .max = 15, .step = 1, .manual = "setErodingSize", .implemented = false},
      &eroding_size);
    v({.key = "segmentation.median_blur_size", .label = "Median blur size", .unit = "px",
       .doc = "Kernel size of the median filter that removes small noisy pixels (odd; 1 = off).",
       .min = 1, .max = 15, .step = 2, .choices = {"1", "3", "5", "7", "9", "11", "13", "15"},
       .manual = "setMedianBlurSize", .implemented = false},
      &median_blur_size);
    v({.key = "segmentation.contours_factor", .label = "Contours factor",
       .doc = "Contours shorter than width*height/factor points are ignored; the smaller the "
              "factor, the bigger a contour must be to count as a user.",
       .min = 1, .max = 10000, .step = 10, .manual = "setContoursFactor", .implemented = false},
      &contours_factor);
  }
};

}  // namespace opensf
