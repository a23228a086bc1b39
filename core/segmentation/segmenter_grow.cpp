// Hysteresis on the background threshold. A foot on the floor seen from
// 1 m up is within segmentation.threshold of the floor behind it everywhere
// below about 5 cm (the depth difference is z h / (camera height - h)), so
// the threshold cuts off the front of the foot and the toe lies 10-15 cm
// beyond the silhouette. Pixels the threshold left out but that are clearly
// in front of the background (grow_threshold) join the tracked user where
// they touch it, as in a hysteresis (Canny) threshold.
//
// It runs after the user's outline, pixels and centroid are known, on the
// user's label only: the centre the geodesic map starts from, the user
// choice and the other users stay the threshold's, and the pixels the
// erosion took off the rest of the outline stay off (a pixel beyond the
// threshold joins only next to one below it: the rim of the foot's cut).
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/segmentation/segmenter.h"

namespace opensf {

cv::Rect Segmenter::growUser(const UserInfo& user, const UserSegment& out, const cv::Mat1w& depth,
                             const cv::Mat1w& background) {
  const double low_m = params_.segmentation.grow_threshold, high_m = params_.segmentation.threshold;
  if (user.contour < 0 || background.size() != depth.size() || !(low_m > 0) || !(low_m < high_m)) return {};
  std::uint8_t label = 0;
  // This frame's candidates come first in the table; later entries are stale
  // (an earlier frame's) and may name the same contour index.
  for (int c = 0; c < kMaxUsers && label == 0; ++c)
    if (candidates_[static_cast<std::size_t>(c)].contour == user.contour) label = static_cast<std::uint8_t>(c + 1);
  if (label == 0) return {};
  const int low = static_cast<int>(std::lround(low_m * 1000.0));
  const int high = static_cast<int>(std::lround(high_m * 1000.0));
  const int w = depth.cols, h = depth.rows;
  // Within a reach of the box of the user and its attached parts, one pixel
  // in from the frame's edge (the 4 neighbours need no checks).
  const cv::Rect box = user.box | attached_box_;
  const int reach = 2 * gapFor(w);
  const cv::Rect bounds = cv::Rect(box.x - reach, box.y - reach, box.width + 2 * reach, box.height + 2 * reach) &
                          cv::Rect(1, 1, w - 2, h - 2);
  if (bounds.empty()) return {};
  // Room for every pixel once, so no frame allocates.
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (grow_stack_.capacity() < pixels) grow_stack_.reserve(pixels);
  grow_stack_.clear();

  std::uint8_t* labels = labels_.ptr<std::uint8_t>(0);  // continuous, w x h
  const std::uint16_t* depth0 = depth.ptr<std::uint16_t>(0);
  const std::uint16_t* background0 = background.ptr<std::uint16_t>(0);
  const auto dstep = static_cast<int>(depth.step1()), bstep = static_cast<int>(background.step1());
  const auto depthAt = [&](int x, int y) { return static_cast<int>(depth0[y * dstep + x]); };
  // How far in front of the background (mm); -1 without both readings.
  const auto inFront = [&](int x, int y) {
    const int d = depth0[y * dstep + x], b = background0[y * bstep + x];
    return d != 0 && b != 0 ? b - d : -1;
  };
  constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
  const auto belowThreshold = [&](int x, int y) {
    const int f = inFront(x, y);
    return f >= low && f <= high;
  };
  // May join: not labelled, in front by `low` and either below the
  // threshold or next to a pixel that is (the eroded rim at the cut).
  const auto joins = [&](int x, int y) {
    if (labels[y * w + x] != 0) return false;
    const int f = inFront(x, y);
    if (f < low) return false;
    if (f <= high) return true;
    for (int k = 0; k < 4; ++k)
      if (belowThreshold(x + kDx[k], y + kDy[k])) return true;
    return false;
  };
  // A step of more than the threshold between two readings is another surface.
  const auto continuous = [&](int x, int y, int nx, int ny) { return std::abs(depthAt(x, y) - depthAt(nx, ny)) <= high; };
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  const auto add = [&](int x, int y) {
    labels[y * w + x] = label;
    grow_stack_.push_back(y * w + x);
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  };
  // Seeds: pixels that may join next to the user's outlines (its own and
  // the parts attached to it; their pixels with a reading): only an outline
  // can touch what lies outside.
  for (int c = -1; c < attached_count_; ++c) {
    const int contour = c < 0 ? user.contour : attached_[static_cast<std::size_t>(c)];
    for (const cv::Point& p : out.contours[static_cast<std::size_t>(contour)]) {
      if (!bounds.contains(p) || labels[p.y * w + p.x] != label || depthAt(p.x, p.y) == 0) continue;
      for (int k = 0; k < 4; ++k) {
        const int nx = p.x + kDx[k], ny = p.y + kDy[k];
        if (bounds.contains({nx, ny}) && joins(nx, ny) && continuous(p.x, p.y, nx, ny)) add(nx, ny);
      }
    }
  }
  while (!grow_stack_.empty()) {
    const int i = grow_stack_.back();
    grow_stack_.pop_back();
    const int x = i % w, y = i / w;
    for (int k = 0; k < 4; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (bounds.contains({nx, ny}) && joins(nx, ny) && continuous(x, y, nx, ny)) add(nx, ny);
    }
  }
  return x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

}  // namespace opensf
