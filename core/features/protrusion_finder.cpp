#include "core/features/protrusion_finder.h"

#include <algorithm>
#include <cmath>

#include "core/util/mat_fill.h"

namespace opensf {
namespace {

constexpr float kFar = 1e6f;  // metres: "no surface here" for the closing's second step
// A protrusion in front of the body has the body around it: at least this
// share of the cells bordering it are body cells. A part the closing flags
// at the silhouette (a leg's or the torso's front, curving away to its sides,
// an arm hanging beside the body) borders the background instead.
constexpr float kMinInsideShare = 0.6f;
// Fewer cells are the depth's noise (a hand at 4 m still covers a dozen).
constexpr int kMinCells = 6;
// The closing's half window, in cells, at most.
constexpr int kMaxHalf = 31;

// Working cells per unit of X/Z (the focal length on the working grid), from
// the two body cells farthest apart on the source's row: X/Z is the ray's
// slope, so the depth's noise does not enter. 0 when the row has one cell.
float cellsPerSlope(const GeodesicMap& map) {
  const int y = map.source.y;
  int left = -1, right = -1;
  for (int x = 0; x < map.width; ++x) {
    if (map.pointAt(x, y).z() <= 0) continue;
    if (left < 0) left = x;
    right = x;
  }
  if (left < 0 || right <= left) return 0;
  const Eigen::Vector3f a = map.pointAt(left, y), b = map.pointAt(right, y);
  const float slope = b.x() / b.z() - a.x() / a.z();
  return slope > 0 ? static_cast<float>(right - left) / slope : 0;
}

}  // namespace

void ProtrusionFinder::find(const GeodesicMap& map, const FeatureParams& params, std::vector<cv::Point>& tips) {
  tips.clear();
  if (!map.valid()) return;
  const int w = map.width, h = map.height;
  const float focal = cellsPerSlope(map);
  const float torso_z = map.pointAt(map.source.x, map.source.y).z();
  if (focal <= 0 || torso_z <= 0) return;
  // The window in cells at the torso's depth (odd, so it is centred).
  const int half =
      std::clamp(static_cast<int>(std::lround(0.5 * params.protrusion_window * focal / torso_z)), 1, kMaxHalf);

  // Depth of the reached body cells (islands left unreached are no body here).
  depth_.create(h, w);
  for (int y = 0; y < h; ++y) {
    float* row = depth_.ptr<float>(y);
    for (int x = 0; x < w; ++x) row[x] = map.distanceAt(x, y) >= 0 ? map.pointAt(x, y).z() : 0.0f;
  }
  // Closing: the farthest body depth around each cell (off the body is 0,
  // never the farthest), then the nearest of those (a cell with no body
  // around has no surface: far, never the nearest).
  morphology_.reserve(w, h, kMaxHalf);  // a person nearer than before allocates nothing
  morphology_.dilate(depth_, dilated_, half, 0.0f);
  for (int y = 0; y < h; ++y) {
    float* row = dilated_.ptr<float>(y);
    for (int x = 0; x < w; ++x)
      if (row[x] <= 0) row[x] = kFar;
  }
  morphology_.erode(dilated_, surface_, half, kFar);
  protrusion_.create(h, w);
  for (int y = 0; y < h; ++y) {
    const float* z = depth_.ptr<float>(y);
    const float* s = surface_.ptr<float>(y);
    float* p = protrusion_.ptr<float>(y);
    for (int x = 0; x < w; ++x) p[x] = z[x] > 0 ? std::max(0.0f, s[x] - z[x]) : 0.0f;
  }

  // Protrusions (8-connected cells past the margin); in each, the cells no
  // neighbour in it exceeds along the body are candidate tips.
  const auto margin = static_cast<float>(params.protrusion_margin);
  const auto min_geodesic = static_cast<float>(params.protrusion_min_geodesic);
  component_.create(h, w);
  fillMat(component_, -1);
  candidates_.clear();
  int label = 0;
  for (int y0 = 0; y0 < h; ++y0)
    for (int x0 = 0; x0 < w; ++x0) {
      if (protrusion_(y0, x0) < margin || component_(y0, x0) >= 0) continue;
      stack_.clear();
      stack_.push_back(y0 * w + x0);
      component_(y0, x0) = label;
      const std::size_t first_candidate = candidates_.size();
      int border_body = 0, border_off = 0, cells = 0;
      bool cut = false;  // touches the image's edge: what is around it is unseen
      while (!stack_.empty()) {
        const int i = stack_.back();
        stack_.pop_back();
        ++cells;
        const int x = i % w, y = i / w;
        const float here = map.distanceAt(x, y);
        bool highest = here >= min_geodesic;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (dx == 0 && dy == 0) continue;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
              cut = true;
              continue;
            }
            if (protrusion_(ny, nx) < margin) {
              if (dx == 0 || dy == 0) ++(depth_(ny, nx) > 0 ? border_body : border_off);
              continue;
            }
            if (map.distanceAt(nx, ny) > here) highest = false;
            if (component_(ny, nx) < 0) {
              component_(ny, nx) = label;
              stack_.push_back(ny * w + nx);
            }
          }
        // Within half a window of the image's edge the surface around is partly unseen.
        const bool inside = x >= half && y >= half && x < w - half && y < h - half;
        if (highest && inside) candidates_.push_back({here, {x, y}});
      }
      if (cells < kMinCells || cut ||
          static_cast<float>(border_body) < kMinInsideShare * static_cast<float>(border_body + border_off))
        candidates_.resize(first_candidate);
      ++label;
    }

  // Farthest first; a tip near a farther one (3D) is the same protrusion's.
  std::sort(candidates_.begin(), candidates_.end(), [](const Tip& a, const Tip& b) {
    if (a.geodesic != b.geodesic) return a.geodesic > b.geodesic;
    return a.pixel.y != b.pixel.y ? a.pixel.y < b.pixel.y : a.pixel.x < b.pixel.x;
  });
  const auto radius = static_cast<float>(params.suppress_radius);
  for (const Tip& c : candidates_) {
    const Eigen::Vector3f p = map.pointAt(c.pixel.x, c.pixel.y);
    const bool near_farther = std::any_of(tips.begin(), tips.end(), [&](const cv::Point& t) {
      return (map.pointAt(t.x, t.y) - p).norm() < radius;
    });
    if (!near_farther) tips.push_back(c.pixel);
  }
}

}  // namespace opensf
