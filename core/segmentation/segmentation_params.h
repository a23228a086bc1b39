#pragma once
#include <string>

#include "core/params/param.h"

namespace opensf {

// The Background module: where the background image comes from.
struct BackgroundParams {
  std::string method = "first";
  int median_frames = 15;
  double learning_rate = 0.05;

  void visit(const ParamVisitor& v) {
    v({.key = "background.method", .label = "Background model",
       .doc = "first: the first frame is the background (BackgroundFirst); median: per-pixel "
              "median of the first frames; running: running average of background pixels; "
              "none: no background frame (floor plane, far range and depth edges removed, person-shaped "
              "components above the floor are users). A "
              "background pixel with no reading never masks a valid pixel.",
       .choices = {"first", "median", "running", "none"}, .manual = "BackgroundFirst"},
      &method);
    v({.key = "background.median_frames", .label = "Median frames", .unit = "frames",
       .doc = "median: the background is the per-pixel median of this many first frames.",
       .min = 1, .max = 100, .step = 1},
      &median_frames);
    v({.key = "background.learning_rate", .label = "Learning rate",
       .doc = "running: weight of the current frame in the running average of background pixels.",
       .min = 0.0, .max = 1.0, .step = 0.005},
      &learning_rate);
  }
};

// SegmentationBackground: subtract, threshold, erode, median, largest contour.
struct SegmentationParams {
  double threshold = 0.15;
  int eroding_size = 3;
  int median_blur_size = 3;
  int contours_factor = 300;
  int user = 0;
  double max_depth = 4.0;
  double depth_edge = 0.15;
  double grow_threshold = 0.03;

  void visit(const ParamVisitor& v) {
    v({.key = "segmentation.threshold", .label = "Threshold", .unit = "m",
       .doc = "How far a pixel must be in front of (or behind) the background to be foreground; "
              "higher values leave less noise.",
       .min = 0.005, .max = 2.0, .step = 0.005, .manual = "setThreshold"},
      &threshold);
    v({.key = "segmentation.eroding_size", .label = "Eroding size", .unit = "px",
       .doc = "Size of the erosion window applied after thresholding to remove noise (0 = off).",
       .min = 0, .max = 15, .step = 1, .manual = "setErodingSize"},
      &eroding_size);
    v({.key = "segmentation.median_blur_size", .label = "Median blur size", .unit = "px",
       .doc = "Kernel size of the median filter that removes small noisy pixels (odd; 1 = off).",
       .min = 1, .max = 15, .step = 2, .choices = {"1", "3", "5", "7", "9", "11", "13", "15"},
       .manual = "setMedianBlurSize"},
      &median_blur_size);
    v({.key = "segmentation.contours_factor", .label = "Contours factor",
       .doc = "Contours enclosing less than width*height/factor pixels are ignored (the manual "
              "counted outline points); the smaller the factor, the bigger a contour must be to "
              "count as a user.",
       .min = 1, .max = 10000, .step = 10, .manual = "setContoursFactor"},
      &contours_factor);
    v({.key = "segmentation.user", .label = "Tracked user",
       .doc = "Id of the user (from the user map) whose silhouette is tracked; 0 = the largest "
              "(background none: the largest standing on the floor, kept while it stays).",
       .min = 0, .max = 255, .step = 1},
      &user);
    v({.key = "segmentation.max_depth", .label = "Max depth", .unit = "m",
       .doc = "background none: readings at or beyond this depth are the far wall (the sensor's "
              "saturated range) and never part of a user.",
       .min = 0.5, .max = 10.0, .step = 0.05},
      &max_depth);
    v({.key = "segmentation.depth_edge", .label = "Depth edge", .unit = "m",
       .doc = "background none: a step larger than this between neighbouring readings is an object "
              "border (the farther side is cut); smaller steps, such as an arm in front of the body, "
              "keep one component.",
       .min = 0.02, .max = 2.0, .step = 0.01},
      &depth_edge);
    v({.key = "segmentation.grow_threshold", .label = "Grow threshold", .unit = "m",
       .doc = "A second, lower threshold (hysteresis): pixels at least this far in front of the "
              "background that touch the tracked user, with no step above the threshold to it, join "
              "the user. Recovers the feet on the floor, which the threshold cuts (0 = off).",
       .min = 0.0, .max = 2.0, .step = 0.005},
      &grow_threshold);
  }
};

}  // namespace opensf
