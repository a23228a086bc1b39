#pragma once
// The Background module: where the background image comes from. One class
// with the methods chosen by name (background.method), so the UI offers a
// drop-down and a preset names it. The model is temporal: its state is a
// copyable value (BackgroundState) so a frame can be re-processed exactly.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/segmentation/segmentation_params.h"

namespace opensf {

enum class BackgroundMethod { First, Median, Running, None };

// Throws Error naming background.method when the name is unknown.
BackgroundMethod backgroundMethodFromName(const std::string& name);

struct BackgroundState {
  cv::Mat1w background;        // mm, 0 = no reading; empty until the first frame
  cv::Mat1f running;           // running: the average in mm (0 = never seen)
  cv::Mat1w samples;           // median: one row per frame, width*height columns
  int frames_seen = 0;

  BackgroundState clone() const;  // deep copy (cv::Mat copies share pixels)
};

class BackgroundModel {
 public:
  using Params = BackgroundParams;

  void setParams(const Params& params);
  const Params& params() const { return params_; }
  BackgroundMethod method() const { return method_; }
  void reset();

  // Learns from `depth` (mm) as the method says and returns the background to
  // subtract from this frame (empty for method none).
  const cv::Mat1w& update(const cv::Mat1w& depth);
  // running: learn only where the user is not, after the frame was segmented.
  void learnRunning(const cv::Mat1w& depth, const cv::Mat1b& user_mask);

  const cv::Mat1w& background() const { return state_.background; }
  BackgroundState saveState() const { return state_.clone(); }
  void restoreState(const BackgroundState& state);

 private:
  void updateMedian(const cv::Mat1w& depth);

  Params params_;
  BackgroundMethod method_ = BackgroundMethod::First;
  BackgroundState state_;
  std::vector<std::uint16_t> column_;  // median: one pixel's samples
};

}  // namespace opensf
