// The Segmenter's path without a background frame (background.method none):
// the foreground without the floor, the far range and the far side of depth
// steps; users are components shaped like a person above the floor.
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/segmentation/segmenter.h"

namespace opensf {
namespace {

// Background none: pixels this close above the floor are floor.
constexpr float kFloorClearance = 0.06f;

// Background none: how far in front of (behind) the user's median depth a
// part cut off it at a depth edge may be, metres (how high: PersonTest::kMaxTop).
constexpr float kPartMaxInFront = 1.0f;
constexpr float kPartMaxBehind = 0.35f;

}  // namespace

void Segmenter::foregroundWithoutBackground(const cv::Mat1w& depth, UserSegment& out) {
  const int max_mm = static_cast<int>(params_.segmentation.max_depth * 1000.0);
  floor_fitter_.fit(depth, rays_, max_mm, out.floor);
  // Depth discontinuities split objects that overlap in the image: a step
  // larger than segmentation.depth_edge between neighbours is an object border.
  const int edge_mm = static_cast<int>(std::lround(params_.segmentation.depth_edge * 1000.0));
  const FloorPlane& floor = out.floor;
  const int w = depth.cols, h = depth.rows;
  // Per row, the nearest reading among each pixel and its left and right
  // neighbours (no reading = never nearer): with the rows above and below, a
  // pixel is on the far side of a step when the 3x3 minimum is more than
  // edge_mm nearer than it. Signed 16-bit so the minimum vectorises on SSE2.
  near3_.resize(static_cast<std::size_t>(3 * w));
  const auto nearRow = [&](int v) {
    std::int16_t* m = near3_.data() + static_cast<std::size_t>(v % 3) * static_cast<std::size_t>(w);
    const auto* d = depth.ptr<std::uint16_t>(v);
    const auto near = [](std::uint16_t z) { return static_cast<std::int16_t>(z == 0 || z > 32767 ? 32767 : z); };
    for (int u = 0; u < w; ++u) m[u] = near(d[u]);
    std::int16_t left = m[0];
    for (int u = 0; u < w; ++u) {
      const std::int16_t here = m[u], right = u + 1 < w ? m[u + 1] : here;
      m[u] = std::min(std::min(left, here), right);
      left = here;
    }
  };
  nearRow(0);
  if (h > 1) nearRow(1);
  for (int v = 0; v < h; ++v) {
    if (v + 1 < h && v >= 1) nearRow(v + 1);
    const auto* d = depth.ptr<std::uint16_t>(v);
    const std::int16_t* m_up = near3_.data() + static_cast<std::size_t>(std::max(0, v - 1) % 3) * static_cast<std::size_t>(w);
    const std::int16_t* m_mid = near3_.data() + static_cast<std::size_t>(v % 3) * static_cast<std::size_t>(w);
    const std::int16_t* m_down = near3_.data() + static_cast<std::size_t>(std::min(h - 1, v + 1) % 3) * static_cast<std::size_t>(w);
    auto* f = out.foreground.ptr<std::uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      const int z_mm = d[u];
      bool fore = z_mm != 0 && z_mm < max_mm;
      if (fore && floor.found) {
        const float z = z_mm * 0.001f;
        const float height = floor.normal.x() * rays_.rx(u) * z + floor.normal.y() * rays_.ry(v) * z +
                             floor.normal.z() * z + floor.d;
        fore = height > kFloorClearance;
      }
      // Only the far side of a step is cut (a ring one pixel wide around the
      // nearer object), so a person keeps its outline; all eight neighbours,
      // so no diagonal joins the two sides.
      const int nearest = std::min(std::min(m_up[u], m_mid[u]), m_down[u]);
      f[u] = fore && z_mm - nearest <= edge_mm ? 255 : 0;
    }
  }
}

bool Segmenter::partOfUserWithoutBackground(const UserInfo& user, std::uint8_t label, const std::vector<cv::Point>& part,
                                            const UserSegment& out, const cv::Mat1w& depth,
                                            const CameraIntrinsics& camera) {
  // The user's own parts are smaller than the user, at about its depth (a
  // head behind a turned shoulder, a hand reaching forward) and no higher
  // than a person; a wall piece is behind it, a tall shelf higher.
  if (cv::contourArea(part) >= user.pixels) return false;
  const PersonShape body = person_test_.measure(labels_, label, user.box, depth, rays_, camera, out.floor);
  constexpr std::uint8_t kPartLabel = 255;  // above every candidate's label (kMaxUsers)
  filler_.fill(labels_, part, kPartLabel);
  const PersonShape shape =
      person_test_.measure(labels_, kPartLabel, cv::boundingRect(part), depth, rays_, camera, out.floor);
  filler_.fill(labels_, part, 0);
  const float behind = shape.median_depth - body.median_depth;
  return behind >= -kPartMaxInFront && behind <= kPartMaxBehind && (!out.floor.found || shape.top <= PersonTest::kMaxTop);
}

int Segmenter::joinStackedPieces(const UserSegment& out, int n) {
  // A stride or an arm across the hips puts a depth edge through the body:
  // legs standing on the floor but too short, and an upper body floating
  // above it, each no person alone. One above the other, touching, at about
  // the same depth, they are one user.
  const int gap = gapFor(out.foreground.cols);
  for (int a = 0; a < pieces_count_ && n < kMaxUsers; ++a) {
    auto& legs = pieces_[static_cast<std::size_t>(a)];
    if (legs.contour < 0) continue;
    const cv::Rect legs_box = cv::boundingRect(out.contours[static_cast<std::size_t>(legs.contour)]);
    for (int b = 0; b < pieces_count_; ++b) {
      auto& upper = pieces_[static_cast<std::size_t>(b)];
      if (b == a || upper.contour < 0) continue;
      const cv::Rect upper_box = cv::boundingRect(out.contours[static_cast<std::size_t>(upper.contour)]);
      if (!PersonTest::isPersonInTwoPieces(legs.shape, legs_box, upper.shape, upper_box, gap)) continue;
      const auto label = static_cast<std::uint8_t>(n + 1);
      filler_.fill(labels_, out.contours[static_cast<std::size_t>(legs.contour)], label);
      filler_.fill(labels_, out.contours[static_cast<std::size_t>(upper.contour)], label);
      is_candidate_[static_cast<std::size_t>(legs.contour)] = 1;
      is_candidate_[static_cast<std::size_t>(upper.contour)] = 1;
      candidates_[static_cast<std::size_t>(n)] = UserInfo{.contour = upper.contour, .on_floor = true};
      overlap_[static_cast<std::size_t>(n)].fill(0);
      sum_u_[static_cast<std::size_t>(n)] = sum_v_[static_cast<std::size_t>(n)] = 0;
      median_z_[static_cast<std::size_t>(n)] = upper.shape.median_depth;
      ++n;
      legs.contour = upper.contour = -1;
      break;
    }
  }
  return n;
}

const UserInfo* Segmenter::chooseWithoutBackground(const std::vector<UserInfo>& users) const {
  // Without a background, a chair or a shelf can pass for a person seated or
  // cut off by the image's bottom: one standing on the floor comes first, the
  // largest of them. The user tracked last frame stays while nobody ranks
  // above it (a person squatting or bending keeps the track).
  const UserInfo* best = nullptr;
  for (const auto& info : users)  // largest first
    if (!best || (info.on_floor && !best->on_floor)) best = &info;
  for (const auto& info : users)
    if (info.id == previous_user_id_ && (info.on_floor || !best->on_floor)) return &info;
  return best;
}

}  // namespace opensf
