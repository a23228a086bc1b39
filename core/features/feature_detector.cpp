#include "core/features/feature_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/mat_fill.h"

namespace opensf {

cv::Point FeatureDetector::climb(const GeodesicMap& map, cv::Point start) const {
  // Steepest ascent over the 8 neighbours; distances strictly increase, so it stops.
  cv::Point p = start;
  float best = map.distanceAt(p.x, p.y);
  for (;;) {
    cv::Point next = p;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = p.x + dx, y = p.y + dy;
        if (x < 0 || y < 0 || x >= map.width || y >= map.height) continue;
        const float d = map.distanceAt(x, y);
        if (d > best) {
          best = d;
          next = {x, y};
        }
      }
    if (next == p) return p;
    p = next;
  }
}

bool FeatureDetector::nearBorder(const GeodesicMap& map, cv::Point p) const {
  const int margin = params_.border_margin;
  if (margin <= 0) return false;
  const int u = p.x * map.step, v = p.y * map.step;
  return u < margin || v < margin || u >= map.width * map.step - margin || v >= map.height * map.step - margin;
}

void FeatureDetector::addProtrusions(const GeodesicMap& map, FeatureSet& out) {
  // A hand on the chest is no extremum (the graph's short cut); it is a
  // protrusion's tip. Tips an extremum already serves add nothing, nor do
  // tips whose protrusion a farther feature's way to the centre crosses near
  // them (the chin in front of the neck, on the head's path), as for the
  // extrema; a path only passing beside the protrusion does not count.
  protrusions_.find(map, params_, protrusion_tips_);
  const auto merge = static_cast<float>(params_.protrusion_merge_radius);
  const float on_path = static_cast<float>(params_.suppress_radius) * 0.5f;
  const std::size_t extrema = out.points.size();
  for (const cv::Point p : protrusion_tips_) {
    if (nearBorder(map, p)) continue;
    const Eigen::Vector3f position = map.pointAt(p.x, p.y);
    const float geodesic = map.distanceAt(p.x, p.y);
    const int component = protrusions_.component()(p.y, p.x);
    const bool served = std::any_of(out.points.begin(), out.points.begin() + static_cast<std::ptrdiff_t>(extrema),
                                    [&](const FeaturePoint& f) { return (f.position - position).norm() < merge; });
    if (served) continue;
    const bool on_a_path = std::any_of(out.points.begin(), out.points.end(), [&](const FeaturePoint& f) {
      return f.geodesic > geodesic && pathPassesNear(map, f, position, geodesic, on_path, [&](cv::Point q) {
               return protrusions_.component()(q.y, q.x) == component;
             });
    });
    if (on_a_path) continue;
    FeaturePoint f = pointOn(map, p, FeatureSource::Protrusion);
    tracePath(map, f);
    out.points.push_back(f);
  }
}

FeaturePoint FeatureDetector::pointOn(const GeodesicMap& map, cv::Point p, FeatureSource source) {
  FeaturePoint f;
  f.working = p;
  f.pixel = {static_cast<float>(p.x * map.step), static_cast<float>(p.y * map.step)};
  f.position = map.pointAt(p.x, p.y);
  f.geodesic = map.distanceAt(p.x, p.y);
  f.source = source;
  return f;
}

void FeatureDetector::tracePath(const GeodesicMap& map, FeaturePoint& f) {
  f.path_begin = static_cast<int>(path_points_.size());
  map.pathToSource(f.working.x, f.working.y, path_points_);
  f.path_length = static_cast<int>(path_points_.size()) - f.path_begin;
}

void FeatureDetector::process(const GeodesicMap& map, FeatureSet& out) {
  out.has_torso = false;
  out.points.clear();
  out.paths.clear();
  out.patch_count = 0;
  out.tip_patches = 0;
  const int rw = std::max(1, params_.iso_patch_resizing.width);
  const int rh = std::max(1, params_.iso_patch_resizing.height);
  out.patches.create(rh, rw);
  if (!map.valid()) {
    fillMat(out.patches, -1);
    return;
  }  // (else every cell is written from the labels below)

  out.has_torso = true;
  out.torso = map.pointAt(map.source.x, map.source.y);
  out.torso_pixel = {static_cast<float>(map.source.x * map.step), static_cast<float>(map.source.y * map.step)};

  // Nearest-neighbour resize of the working map to the iso-patch grid; at
  // the working grid's own size (the default) that is the map itself, read
  // in place (a view: 77 KB less written and read again per frame).
  cv::Mat1f resized;
  // Only the cells that may be on the body and a one-cell margin (off the
  // body: every smoothed value outside is -1, as the median of -1s) are
  // smoothed, banded and scanned below; the rest is off the body.
  cv::Rect body(0, 0, rw, rh);
  if (rw == map.width && rh == map.height) {
    resized = map.distance();
    if (!map.cells.empty())
      body = cv::Rect(map.cells.x - 1, map.cells.y - 1, map.cells.width + 2, map.cells.height + 2) & body;
  } else {
    resized_.create(rh, rw);
    source_x_.resize(static_cast<std::size_t>(rw));
    for (int x = 0; x < rw; ++x) source_x_[static_cast<std::size_t>(x)] = std::min(map.width - 1, x * map.width / rw);
    for (int y = 0; y < rh; ++y) {
      const int sy = std::min(map.height - 1, y * map.height / rh);
      auto* row = resized_.ptr<float>(y);
      for (int x = 0; x < rw; ++x) row[x] = map.distanceAt(source_x_[static_cast<std::size_t>(x)], sy);
    }
    resized = resized_;
  }
  // 3x3 median against speckle; it must not grow the body, only smooth it.
  // (Into a continuous header of the box's size over a buffer kept at the
  // grid's: no allocation when the box changes.)
  if (smoothed_.rows != rh || smoothed_.cols != rw) smoothed_.create(rh, rw);
  cv::Mat1f smoothed(body.height, body.width, smoothed_.ptr<float>(0));
  cv::medianBlur(resized(body), smoothed, 3);
  const float band_width = static_cast<float>(std::max(1e-3, params_.iso_patch_width));
  // Bands and patch labels on a grid with a one-cell border off the body
  // (band -1), so the flood below needs no bounds checks.
  const int ps = rw + 2;
  // One more row than the border (-1, never a patch): the flood reads its
  // neighbours four cells at a time, one past the last cell's.
  bands_.create(rh + 3, ps);  // the border here, the inside row by row below
  std::fill_n(bands_.ptr<int>(0), ps, -1);
  std::fill_n(bands_.ptr<int>(rh + 1), 2 * ps, -1);
  const std::size_t cells = static_cast<std::size_t>(ps) * static_cast<std::size_t>(rh + 3);
  labels_.assign(cells, -1);
  if (stack_.size() < cells) stack_.resize(cells);  // a cell is pushed once: room for all
  // The smoothed distances on the same padded grid, so the flood reads them
  // by cell index (no division back to x and y per cell).
  smoothed_padded_.create(rh + 2, ps);
  for (int y = 0; y < rh; ++y) {
    auto* b = bands_.ptr<int>(y + 1) + 1;
    if (y < body.y || y >= body.y + body.height) {
      std::fill_n(b - 1, ps, -1);
      continue;
    }
    std::fill(b - 1, b + body.x, -1);
    std::fill(b + body.x + body.width, b + rw + 1, -1);
    const auto* r = resized.ptr<float>(y) + body.x;
    const auto* s = smoothed.ptr<float>(y - body.y);
    b += body.x;
    std::copy_n(s, body.width, smoothed_padded_.ptr<float>(y + 1) + 1 + body.x);
    int x = 0;
#if CV_SIMD128
    // Four at a time (GCC leaves the division with its condition scalar);
    // divps and the truncation give the scalar loop's values.
    const cv::v_float32x4 zero = cv::v_setzero_f32(), width = cv::v_setall_f32(band_width);
    const cv::v_int32x4 none = cv::v_setall_s32(-1);
    for (; x + 4 <= body.width; x += 4) {
      const cv::v_float32x4 rv = cv::v_load(r + x), sv = cv::v_load(s + x);
      const cv::v_int32x4 off = cv::v_reinterpret_as_s32((rv < zero) | (sv < zero));
      cv::v_store(b + x, cv::v_select(off, none, cv::v_trunc(sv / width)));
    }
#endif
    for (; x < body.width; ++x) b[x] = (r[x] < 0 || s[x] < 0) ? -1 : static_cast<int>(s[x] / band_width);
  }

  // Iso-patches: 8-connected regions of one band, flooded with an explicit
  // stack, neighbours in the same order as a dy-then-dx scan (ties for a
  // patch's farthest pixel go to the first one met).
  tips_.clear();
  int* labels = labels_.data();
  const int* bands = bands_.ptr<int>(0);
  const float* smooth = smoothed_padded_.ptr<float>(0);
  const int neighbours[8] = {-ps - 1, -ps, -ps + 1, -1, 1, ps - 1, ps, ps + 1};
  int* stack = stack_.data();
  const int scan_end = body.x + body.width;  // (bands are -1 outside the body's box: no patch starts there)
  for (int y = body.y; y < body.y + body.height; ++y) {
    for (int x = body.x; x < scan_end; ++x) {
#if CV_SIMD128
      // Most cells start no patch (off the body, or flooded already): skip
      // them four at a time up to the first that does. Nothing is flooded
      // between, so it is the cell the scalar scan stops at.
      for (const int* b = bands + (y + 1) * ps + 1; x + 4 <= scan_end; x += 4) {
        const int starts = cv::v_signmask((cv::v_load(b + x) >= cv::v_setzero_s32()) &
                                          (cv::v_load(labels + (b - bands) + x) < cv::v_setzero_s32()));
        if (starts != 0) {
          x += __builtin_ctz(static_cast<unsigned>(starts));
          break;
        }
      }
      if (x >= scan_end) break;
#endif
      const int start = (y + 1) * ps + x + 1;
      if (bands[start] < 0 || labels[start] >= 0) continue;
      const int band = bands[start];
      const int label = out.patch_count++;
      bool higher_neighbour = false;
      Tip tip{-1.0f, {x, y}};
      int top = 0;
      stack[top++] = start;
      labels[start] = label;
#if CV_SIMD128
      const cv::v_int32x4 vband = cv::v_setall_s32(band), unlabelled = cv::v_setzero_s32();
#endif
      while (top > 0) {
        const int i = stack[--top];
        const float here = smooth[i];  // (the border's values are never read: band -1)
        if (here > tip.distance) tip = {here, {i % ps - 1, i / ps - 1}};
#if CV_SIMD128
        // The eight neighbours without a branch each (whether one joins is
        // a coin toss): the rows above and below and the row itself, four
        // cells from i - 1 on; bit k of `joins` is neighbours[k]. They are
        // pushed in that order, as the scalar loop below pushes them.
        const auto row = [&](int from, cv::v_int32x4& higher) {
          const cv::v_int32x4 b = cv::v_load(bands + from), l = cv::v_load(labels + from);
          higher = b > vband;
          return cv::v_signmask((b == vband) & (l < unlabelled));
        };
        cv::v_int32x4 higher_up, higher_here, higher_down;
        const int up = row(i - ps - 1, higher_up), here_row = row(i - 1, higher_here), down = row(i + ps - 1, higher_down);
        const int higher = (cv::v_signmask(higher_up) & 7) | (cv::v_signmask(higher_here) & 5) |
                           (cv::v_signmask(higher_down) & 7);
        higher_neighbour |= higher != 0;
        // (i itself, lane 1 of its row, is labelled: never a join)
        int joins = (up & 7) | ((here_row & 1) << 3) | ((here_row & 4) << 2) | ((down & 7) << 5);
        while (joins != 0) {
          const int j = i + neighbours[__builtin_ctz(static_cast<unsigned>(joins))];
          joins &= joins - 1;
          labels[j] = label;
          stack[top++] = j;
        }
#else
        for (const int off : neighbours) {
          const int j = i + off;
          if (bands[j] > band) higher_neighbour = true;
          if (bands[j] == band && labels[j] < 0) {
            labels[j] = label;
            stack[top++] = j;
          }
        }
#endif
      }
      if (!higher_neighbour) tips_.push_back(tip);
    }
  }
  for (int y = 0; y < rh; ++y)
    std::copy_n(labels + (y + 1) * ps + 1, rw, out.patches.ptr<int>(y));
  out.tip_patches = static_cast<int>(tips_.size());

  // Each tip climbs the working map to its local maximum.
  candidates_.clear();
  for (const Tip& tip : tips_) {
    cv::Point p{std::min(map.width - 1, (tip.pixel.x * map.width + map.width / 2) / rw),
                std::min(map.height - 1, (tip.pixel.y * map.height + map.height / 2) / rh)};
    if (map.distanceAt(p.x, p.y) < 0) {
      // The resize can land next to the body by a pixel: take the original sample.
      p = {std::min(map.width - 1, tip.pixel.x * map.width / rw), std::min(map.height - 1, tip.pixel.y * map.height / rh)};
      if (map.distanceAt(p.x, p.y) < 0) continue;
    }
    p = climb(map, p);
    if (nearBorder(map, p)) continue;
    const bool duplicate = std::any_of(candidates_.begin(), candidates_.end(),
                                       [&](const FeaturePoint& f) { return f.working == p; });
    if (duplicate) continue;
    candidates_.push_back(pointOn(map, p, FeatureSource::Extremum));
  }

  // Paths first: the suppression below looks along them.
  path_points_.clear();
  for (FeaturePoint& f : candidates_) tracePath(map, f);
  // Suppress a feature that has a farther one near it, in 3D and along the
  // body (the 2012 rule), or that lies on a farther feature's path to the
  // centre (a wrist below its fist: the fist's path runs through it).
  const float radius = static_cast<float>(params_.suppress_radius);
  const float on_path = radius * 0.5f;
  for (const FeaturePoint& a : candidates_) {
    const bool suppressed = std::any_of(candidates_.begin(), candidates_.end(), [&](const FeaturePoint& b) {
      if (!(b.geodesic > a.geodesic)) return false;
      if (std::abs(b.geodesic - a.geodesic) < radius && (b.position - a.position).norm() < radius) return true;
      return pathPassesNear(map, b, a.position, a.geodesic, on_path, [](cv::Point) { return true; });
    });
    if (!suppressed) out.points.push_back(a);
  }
  if (params_.protrusions) addProtrusions(map, out);
  std::sort(out.points.begin(), out.points.end(), [](const FeaturePoint& a, const FeaturePoint& b) {
    if (a.geodesic != b.geodesic) return a.geodesic > b.geodesic;
    return a.working.y != b.working.y ? a.working.y < b.working.y : a.working.x < b.working.x;
  });
  for (FeaturePoint& f : out.points) {
    const int begin = f.path_begin;
    f.path_begin = static_cast<int>(out.paths.size());
    out.paths.insert(out.paths.end(), path_points_.begin() + begin, path_points_.begin() + begin + f.path_length);
  }
}

}  // namespace opensf
