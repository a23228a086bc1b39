#include "core/segmentation/background_model.h"

#include <algorithm>

#include "core/util/error.h"

namespace opensf {

BackgroundMethod backgroundMethodFromName(const std::string& name) {
  if (name == "first") return BackgroundMethod::First;
  if (name == "median") return BackgroundMethod::Median;
  if (name == "running") return BackgroundMethod::Running;
  if (name == "none") return BackgroundMethod::None;
  throw Error("background.method '" + name + "' is unknown (expected first, median, running or none)");
}

BackgroundState BackgroundState::clone() const {
  BackgroundState copy;
  copy.background = background.clone();
  copy.running = running.clone();
  copy.samples = samples.clone();
  copy.frames_seen = frames_seen;
  return copy;
}

void BackgroundModel::setParams(const Params& params) {
  const BackgroundMethod method = backgroundMethodFromName(params.method);
  const bool relearn = method != method_ || params.median_frames != params_.median_frames;
  params_ = params;
  method_ = method;
  if (relearn) reset();
}

void BackgroundModel::reset() {
  state_.background.release();
  state_.running.release();
  state_.samples.release();
  state_.frames_seen = 0;
}

void BackgroundModel::restoreState(const BackgroundState& state) {
  // copyTo reuses our buffers when the sizes match.
  state.background.copyTo(state_.background);
  state.running.copyTo(state_.running);
  state.samples.copyTo(state_.samples);
  state_.frames_seen = state.frames_seen;
}

const cv::Mat1w& BackgroundModel::update(const cv::Mat1w& depth) {
  // A frame of another size starts the model afresh (a different source).
  if (!state_.background.empty() && state_.background.size() != depth.size()) reset();
  switch (method_) {
    case BackgroundMethod::None:
      state_.background.release();
      break;
    case BackgroundMethod::First:
      if (state_.frames_seen == 0) depth.copyTo(state_.background);
      break;
    case BackgroundMethod::Median:
      if (state_.frames_seen < params_.median_frames) updateMedian(depth);
      break;
    case BackgroundMethod::Running:
      if (state_.frames_seen == 0) {
        depth.convertTo(state_.running, CV_32F);
        depth.copyTo(state_.background);
      }
      break;
  }
  ++state_.frames_seen;
  return state_.background;
}

void BackgroundModel::updateMedian(const cv::Mat1w& depth) {
  const int n_pixels = depth.rows * depth.cols;
  const int n_frames = std::max(1, params_.median_frames);
  if (state_.samples.empty()) state_.samples.create(n_frames, n_pixels);
  const int k = state_.frames_seen;  // this frame's row
  depth.reshape(1, 1).copyTo(state_.samples.row(k));
  // The median of the frames seen so far, so the model is usable from frame 0;
  // the cost (a partial sort per pixel) is paid only while learning.
  state_.background.create(depth.rows, depth.cols);
  auto* out = state_.background.ptr<std::uint16_t>(0);
  column_.resize(static_cast<std::size_t>(n_frames));
  for (int i = 0; i < n_pixels; ++i) {
    int count = 0;
    for (int f = 0; f <= k; ++f) {
      const std::uint16_t value = state_.samples(f, i);
      if (value != 0) column_[static_cast<std::size_t>(count++)] = value;  // no reading is not a sample
    }
    if (count == 0) {
      out[i] = 0;
      continue;
    }
    auto mid = column_.begin() + count / 2;
    std::nth_element(column_.begin(), mid, column_.begin() + count);
    out[i] = *mid;
  }
}

void BackgroundModel::learnRunning(const cv::Mat1w& depth, const cv::Mat1b& user_mask) {
  if (method_ != BackgroundMethod::Running || state_.running.empty() || state_.frames_seen <= 1) return;
  const float rate = static_cast<float>(params_.learning_rate);
  for (int v = 0; v < depth.rows; ++v) {
    const auto* d = depth.ptr<std::uint16_t>(v);
    const auto* user = user_mask.empty() ? nullptr : user_mask.ptr<std::uint8_t>(v);
    auto* avg = state_.running.ptr<float>(v);
    auto* bg = state_.background.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (d[u] == 0 || (user && user[u])) continue;  // only background readings are learned
      avg[u] = avg[u] == 0 ? d[u] : avg[u] + rate * (d[u] - avg[u]);
      bg[u] = static_cast<std::uint16_t>(avg[u] + 0.5f);
    }
  }
}

}  // namespace opensf
