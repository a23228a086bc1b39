#include "core/pipeline/pixel_explanation.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace opensf {
namespace {

int thresholdMm(double threshold_m) { return static_cast<int>(std::lround(threshold_m * 1000.0)); }

// printf-style formatting for the hover lines (format checked by the compiler).
[[gnu::format(printf, 1, 2)]] std::string formatted(const char* format, ...) {
  char buffer[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

std::string why(SegmentationVerdict verdict, const SegmentationPixelInfo& info, int threshold_mm, int tracked) {
  const int diff = std::abs(info.depth_mm - info.background_mm);
  switch (verdict) {
    case SegmentationVerdict::InTrackedUser:
      return "in: the tracked user (" + std::to_string(info.user) + ")";
    case SegmentationVerdict::InTrackedUserFilled:
      return "in: the tracked user (" + std::to_string(info.user) + "), a hole inside the contour, filled";
    case SegmentationVerdict::OutNoReading: return "out: no reading";
    case SegmentationVerdict::OutBackground:
      return "out: floor, far range or a depth edge (background method none)";
    case SegmentationVerdict::OutBelowThreshold:
      return "out: |depth - background| = " + std::to_string(diff) + " mm <= threshold " +
             std::to_string(threshold_mm) + " mm";
    case SegmentationVerdict::OutRemovedByFilter:
      return info.background_mm == 0
                 ? "out: the background has no reading here, but erosion/median removed it"
                 : "out: |depth - background| = " + std::to_string(diff) +
                       " mm > threshold, removed by erosion/median";
    case SegmentationVerdict::OutSmallContour: return "out: foreground, but not in a person-sized contour";
    case SegmentationVerdict::OutOtherUser:
      return "out: user " + std::to_string(info.user) + ", not the tracked user (" + std::to_string(tracked) + ")";
  }
  return {};
}

}  // namespace

SegmentationPixelInfo explainSegmentationPixel(const FrameResult& r, cv::Point p, double threshold_m) {
  const UserSegment& s = r.segment;
  const auto at = [&](const cv::Mat1b& m) { return m.empty() ? 0 : static_cast<int>(m(p)); };
  SegmentationPixelInfo info;
  info.depth_mm = r.depth(p);
  info.background_mm = r.background.empty() ? -1 : r.background(p);
  info.user = at(s.user_map);
  const bool in_user = at(s.user_mask) != 0;
  const bool foreground = at(s.foreground) != 0;
  const int threshold_mm = thresholdMm(threshold_m);
  using V = SegmentationVerdict;
  if (info.depth_mm == 0)
    info.verdict = V::OutNoReading;
  else if (in_user)
    info.verdict = foreground ? V::InTrackedUser : V::InTrackedUserFilled;
  else if (info.background_mm < 0 && !foreground)
    info.verdict = V::OutBackground;
  else if (info.background_mm > 0 && std::abs(info.depth_mm - info.background_mm) <= threshold_mm)
    info.verdict = V::OutBelowThreshold;
  else if (!foreground)
    info.verdict = V::OutRemovedByFilter;
  else if (info.user != 0)
    info.verdict = V::OutOtherUser;
  else
    info.verdict = V::OutSmallContour;
  info.in = info.verdict == V::InTrackedUser || info.verdict == V::InTrackedUserFilled;
  info.text = why(info.verdict, info, threshold_mm, s.user_id);
  return info;
}

int isoPatchAt(const FeatureSet& f, const GeodesicMap& m, int x, int y) {
  if (f.patches.empty() || m.width <= 0 || m.height <= 0) return -1;
  const int px = std::min(f.patches.cols - 1, x * f.patches.cols / m.width);
  const int py = std::min(f.patches.rows - 1, y * f.patches.rows / m.height);
  return f.patches(py, px);
}

GeodesicPixelInfo explainGeodesicPixel(const FrameResult& r, cv::Point working) {
  const GeodesicMap& m = r.geodesic;
  GeodesicPixelInfo info;
  info.working = working;
  info.input = working * m.step;
  const float d = m.distanceAt(working.x, working.y);
  if (d >= 0) info.distance = d;
  info.island = !m.islands.empty() && m.islands(working) != 0;
  info.patch = isoPatchAt(r.features, m, working.x, working.y);
  const std::string where =
      formatted("working (%d, %d) = input (%d, %d): ", working.x, working.y, info.input.x, info.input.y);
  if (!info.distance)
    info.text = where + "not on the body or not reached" + (info.island ? " (island)" : "");
  else
    info.text = where + formatted("geodesic %.3f m, patch %d", *info.distance, info.patch) +
                (info.island ? ", island (bridged)" : "");
  return info;
}

DepthPixelInfo explainDepthPixel(const FrameResult& r, cv::Point p) {
  DepthPixelInfo info;
  info.pixel = p;
  info.depth_mm = r.depth(p);
  if (info.depth_mm == 0) {
    info.text = formatted("(u,v) = (%d, %d)  no reading", p.x, p.y);
    return info;
  }
  info.point = r.intrinsics.backProject(static_cast<float>(p.x), static_cast<float>(p.y), info.depth_mm / 1000.0f);
  info.text = formatted("(u,v) = (%d, %d)  %d mm  X,Y,Z = (%.3f, %.3f, %.3f) m", p.x, p.y, info.depth_mm,
                        info.point->x(), info.point->y(), info.point->z());
  return info;
}

}  // namespace opensf
