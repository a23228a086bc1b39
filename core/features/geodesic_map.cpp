#include "core/features/geodesic_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include <opencv2/core/hal/intrin.hpp>

#include "core/util/mat_fill.h"

namespace opensf {
namespace {

constexpr float kBucketWidth = 0.001f;  // metres per bucket (Dial queue)
constexpr int kBridgeReach = 24;          // input pixels an island may be from the body
constexpr std::size_t kMinIsland = 8;     // smaller islands are noise, not body parts
// Metres, at most, that an island lies behind the body where it is nearest
// it: a part of the body cut off by a depth step behind it (the far arm
// side-on) lies within the body's own depth. A second person a step behind,
// merged into the user's mask where the two overlap in the image, lies
// farther (0.9 m in synthetic:demo with synthetic.second_person, 0.6 m in
// the Skeltrack two-person frame); bridged, they took a hand label (that
// clip's mean joint error 9.6 cm, 6.8 with the limit). In front there is no
// limit: a foot kicked at the camera hides its shin and lies 0.5 m before
// the knee (a 3D limit of 0.4 m cut it off at synthetic:demo frame 810).
constexpr float kMaxBridgeBehind = 0.4f;

// The bucket of a distance (through int: a float to size_t conversion costs
// a compare and a branch).
inline int bucketOf(float d) { return static_cast<int>(d / kBucketWidth); }

int workingStep(int input_width, int working_width) {
  return std::max(1, input_width / std::max(1, working_width));
}

}  // namespace

cv::Mat1f GeodesicMap::distance() const {
  if (distance_padded.empty()) return {};
  return distance_padded(cv::Rect(1, 1, width, height));
}

void GeodesicMap::pathToSource(int x, int y, std::vector<cv::Point>& path) const {
  if (!valid() || x < 0 || y < 0 || x >= width || y >= height) return;
  const int* pred = predecessor_padded.ptr<int>(0);
  const float* dist = distance_padded.ptr<float>(0);
  int i = index(x, y);
  if (dist[i] < 0) return;
  // A predecessor chain strictly decreases in distance, so it ends; the
  // bound guards against a corrupted map all the same.
  for (int guard = 0; i >= 0 && guard <= width * height; ++guard) {
    path.push_back(pixelOf(i));
    i = pred[i];
  }
}

bool GeodesicMapper::Written::wrote(const GeodesicMap& map) const {
  const auto same = [](const cv::Mat& held, const cv::Mat& image) {
    return !held.empty() && held.data == image.data && held.size() == image.size() && held.step == image.step &&
           held.type() == image.type();
  };
  return same(distance, map.distance_padded) && same(predecessor, map.predecessor_padded) &&
         same(points, map.points_padded) && same(islands, map.islands);
}

void GeodesicMapper::clearCells(GeodesicMap& out, cv::Rect area, cv::Rect keep) {
  const int stride = out.stride();
  auto* pts = out.points_padded.ptr<cv::Vec3f>(0);
  auto* dist = out.distance_padded.ptr<float>(0);
  auto* pred = out.predecessor_padded.ptr<int>(0);
  const auto clear = [&](cv::Rect r) {
    for (int y = r.y; y < r.y + r.height; ++y) {
      const int i = (y + 1) * stride + r.x + 1;
      std::fill_n(pts + i, r.width, cv::Vec3f(0, 0, 0));
      std::fill_n(dist + i, r.width, -1.0f);
      std::fill_n(pred + i, r.width, -1);
      std::fill_n(out.islands.ptr<std::uint8_t>(y) + r.x, r.width, std::uint8_t{0});
    }
  };
  forEachPieceOutside(area, keep, clear);
}

void GeodesicMapper::clearBorder(GeodesicMap& out) {
  const auto frame = [](auto& image, auto value) {
    using T = std::remove_reference_t<decltype(value)>;
    const int last = image.rows - 1;
    std::fill_n(image.template ptr<T>(0), image.cols, value);
    std::fill_n(image.template ptr<T>(last), image.cols, value);
    for (int y = 1; y < last; ++y) image.template ptr<T>(y)[0] = image.template ptr<T>(y)[image.cols - 1] = value;
  };
  frame(out.distance_padded, -1.0f);
  frame(out.predecessor_padded, -1);
  frame(out.points_padded, cv::Vec3f(0, 0, 0));
}

void GeodesicMapper::process(const cv::Mat1w& depth, const cv::Mat1b& user_mask, cv::Rect mask_box,
                             cv::Point2f centroid, const CameraIntrinsics& camera, GeodesicMap& out) {
  out.source = {-1, -1};
  out.max_distance = 0;
  out.body_pixels = out.reached_pixels = out.island_pixels = 0;
  if (depth.empty() || user_mask.size() != depth.size()) {
    out.width = out.height = 0;
    out.cells = {};
    out.distance_padded.release();
    out.predecessor_padded.release();
    out.points_padded.release();
    out.islands.release();
    written_ = {};
    return;
  }
  const int step = workingStep(depth.cols, params_.geodesic.working_width);
  const int w = (depth.cols + step - 1) / step, h = (depth.rows + step - 1) / step;
  out.width = w;
  out.height = h;
  out.step = step;
  const int stride = w + 2;
  rays_.build(camera, w, h, step);
  out.distance_padded.create(h + 2, stride);
  out.predecessor_padded.create(h + 2, stride);
  out.points_padded.create(h + 2, stride);
  out.islands.create(h, w);
  // Buffers this mapper wrote last frame are off the body outside the cells
  // it wrote then: only those are cleared (below), not the whole grids
  // (about 400 KB a frame at 160 x 120). Other buffers (a new output each
  // frame, as the session's) get their one-cell border and every cell but
  // this frame's cleared: those are written below.
  const bool reused = written_.wrote(out);
  if (!reused) clearBorder(out);

  // The 4-neighbourhood first: with 4 neighbours only those are read.
  offsets_ = {-1, 1, -stride, stride, -stride - 1, -stride + 1, stride - 1, stride + 1};

  // Back-project the body once; the edges read these points.
  auto* pts = out.points_padded.ptr<cv::Vec3f>(0);
  auto* dist = out.distance_padded.ptr<float>(0);
  auto* pred = out.predecessor_padded.ptr<int>(0);
  const float cu = centroid.x / static_cast<float>(step), cv_ = centroid.y / static_cast<float>(step);
  float best = std::numeric_limits<float>::max();
  int source = -1;
  // The cells whose input pixel lies in the mask's box, [x0, x1) x [y0, y1);
  // every other cell is off the body.
  const cv::Rect box = mask_box & cv::Rect(0, 0, depth.cols, depth.rows);
  const auto firstCell = [&](int pixel) { return (pixel + step - 1) / step; };
  const int x0 = box.empty() ? 0 : firstCell(box.x), x1 = box.empty() ? 0 : std::min(w, firstCell(box.x + box.width));
  const int y0 = box.empty() ? 0 : firstCell(box.y), y1 = box.empty() ? 0 : std::min(h, firstCell(box.y + box.height));
  cells_ = cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
  out.cells = cells_;
  clearCells(out, reused ? written_.cells : cv::Rect(0, 0, w, h), cells_);
  // Every cell of cells_ is written below (distance, point, island) or by
  // the Dijkstra (predecessor, from -1), and nothing outside it.
  written_.distance = out.distance_padded;
  written_.predecessor = out.predecessor_padded;
  written_.points = out.points_padded;
  written_.islands = out.islands;
  written_.cells = cells_;
  int body_pixels = 0;
  for (int y = y0; y < y1; ++y) {
    std::fill(pred + (y + 1) * stride + x0 + 1, pred + (y + 1) * stride + x1 + 1, -1);
    const auto* d = depth.ptr<std::uint16_t>(y * step);
    const auto* m = user_mask.ptr<std::uint8_t>(y * step);
    const float ry = rays_.ry(y);
    int x = x0;
#if CV_SIMD128
    // Four cells at a time, without a branch at the body's edge: each lane
    // computes the scalar code's floats (below); off the body the selects
    // give its zeros and -1. The source is the first cell of least d2, as
    // the scalar scan's "d2 < best" finds it.
    {
      const cv::v_float32x4 mm = cv::v_setall_f32(0.001f), vry = cv::v_setall_f32(ry);
      const cv::v_float32x4 zero = cv::v_setzero_f32(), inf = cv::v_setall_f32(std::numeric_limits<float>::infinity());
      const cv::v_float32x4 none = cv::v_setall_f32(-1.0f), lane(0, 1, 2, 3);
      const cv::v_float32x4 dv = cv::v_setall_f32(static_cast<float>(y) - cv_);
      const cv::v_float32x4 dv2 = dv * dv;
      const cv::v_uint32x4 no_reading = cv::v_setzero_u32();
      for (; x + 4 <= x1; x += 4) {
        const int u = x * step;
        const cv::v_uint32x4 raw(d[u], d[u + step], d[u + 2 * step], d[u + 3 * step]);
        const cv::v_uint32x4 marked(m[u], m[u + step], m[u + 2 * step], m[u + 3 * step]);
        const cv::v_float32x4 on = cv::v_reinterpret_as_f32((raw != no_reading) & (marked != no_reading));
        const int on_bits = cv::v_signmask(on);
        const int i = (y + 1) * stride + x + 1;
        if (on_bits == 0) {  // outside the body: the common case in a box's corners
          cv::v_store_interleave(pts[i].val, zero, zero, zero);
          cv::v_store(dist + i, none);
          continue;
        }
        const cv::v_float32x4 z = cv::v_cvt_f32(cv::v_reinterpret_as_s32(raw)) * mm;
        cv::v_store_interleave(pts[i].val, cv::v_select(on, cv::v_load(rays_.rx() + x) * z, zero),
                               cv::v_select(on, vry * z, zero), cv::v_select(on, z, zero));
        cv::v_store(dist + i, cv::v_select(on, inf, none));
        body_pixels += __builtin_popcount(static_cast<unsigned>(on_bits));
        const cv::v_float32x4 du = cv::v_setall_f32(static_cast<float>(x)) + lane - cv::v_setall_f32(cu);
        const cv::v_float32x4 candidate = cv::v_select(on, du * du + dv2, inf);
        const float least = cv::v_reduce_min(candidate);
        if (least < best) {
          best = least;
          source = i + __builtin_ctz(static_cast<unsigned>(cv::v_signmask(candidate == cv::v_setall_f32(least))));
        }
      }
    }
#endif
    for (; x < x1; ++x) {
      const int u = x * step;
      const int i = (y + 1) * stride + x + 1;
      if (!m[u] || d[u] == 0) {
        pts[i] = {0, 0, 0};
        dist[i] = -1;  // not on the body
        continue;
      }
      const float z = d[u] * 0.001f;
      pts[i] = {rays_.rx(x) * z, ry * z, z};
      dist[i] = std::numeric_limits<float>::infinity();  // on the body, not reached yet
      ++body_pixels;
      const float du = static_cast<float>(x) - cu, dv = static_cast<float>(y) - cv_;
      const float d2 = du * du + dv * dv;
      if (d2 < best) {
        best = d2;
        source = i;
      }
    }
  }
  out.body_pixels = body_pixels;
  seeds_.clear();
  if (source >= 0) {
    out.source = out.pixelOf(source);
    dist[source] = 0;
    seeds_.push_back(source);
    run(out);
  }
  // Body pixels the source cannot reach over gated edges are islands; the
  // reached ones are counted on the way (bridging below counts again).
  // Outside the box nothing is on the body (and the islands are zero).
  // The counts and the maximum in locals: through `out` every island byte
  // written might alias them, so each cell would store and load them again.
  int island_pixels = 0, reached_pixels = 0;
  float max_distance = 0;
  for (int y = y0; y < y1; ++y) {
    auto* island = out.islands.ptr<std::uint8_t>(y);
    const float* row = dist + (y + 1) * stride + 1;
    int x = x0;
#if CV_SIMD128
    // Four cells at a time: the counts are integers and the maximum of the
    // same values is the same float in any order (they are >= 0, 0 is the
    // start: a cell not reached adds 0).
    const cv::v_float32x4 zero = cv::v_setzero_f32(), inf = cv::v_setall_f32(std::numeric_limits<float>::infinity());
    cv::v_float32x4 vmax = zero;
    cv::v_int32x4 unreached_count = cv::v_setzero_s32(), reached_count = cv::v_setzero_s32();
    for (; x + 4 <= x1; x += 4) {
      const cv::v_float32x4 v = cv::v_load(row + x);
      const cv::v_int32x4 unreached = cv::v_reinterpret_as_s32(v == inf);  // -1 or 0 per lane
      const cv::v_float32x4 reached = (v >= zero) & (v != inf);
      unreached_count -= unreached;
      reached_count -= cv::v_reinterpret_as_s32(reached);
      vmax = cv::v_max(vmax, cv::v_select(reached, v, zero));
      const cv::v_int16x8 halves = cv::v_pack(unreached, unreached);  // -1 -> 255 as bytes
      const unsigned four = cv::v_reinterpret_as_u32(cv::v_pack(halves, halves)).get0();
      std::memcpy(island + x, &four, sizeof four);
    }
    island_pixels += cv::v_reduce_sum(unreached_count);
    reached_pixels += cv::v_reduce_sum(reached_count);
    max_distance = std::max(max_distance, cv::v_reduce_max(vmax));
#endif
    for (; x < x1; ++x) {
      const bool unreached = std::isinf(row[x]);
      const bool reached = row[x] >= 0 && !unreached;
      island[x] = unreached ? 255 : 0;
      island_pixels += unreached;
      reached_pixels += reached;
      max_distance = reached ? std::max(max_distance, row[x]) : max_distance;
    }
  }
  out.island_pixels = island_pixels;
  out.reached_pixels = reached_pixels;
  out.max_distance = max_distance;
  if (island_pixels == 0) return;
  if (params_.geodesic.bridge_islands) bridgeIslands(out);
  reached_pixels = 0;
  max_distance = 0;

  // Still unreached: no distance ("none", -1).
  for (int y = y0; y < y1; ++y) {
    float* row = dist + (y + 1) * stride + 1;
    for (int x = x0; x < x1; ++x) {
      if (row[x] < 0) continue;
      if (std::isinf(row[x])) {
        row[x] = -1;
      } else {
        ++reached_pixels;
        max_distance = std::max(max_distance, row[x]);
      }
    }
  }
  out.reached_pixels = reached_pixels;
  out.max_distance = max_distance;
}

void GeodesicMapper::run(GeodesicMap& out) {
  if (params_.queue == GeodesicQueue::BinaryHeap)
    runHeap(out);
  else
    runBuckets(out);
}

// Of the `count` cells from `first` on one grid row, the first reached one
// (a distance, finite) whose squared 3D distance to cell a is below `best`
// and least; `best` becomes it. -1 (best unchanged) if none. What a scan
// with "gap < best" finds: the first cell with the least gap, so four
// gaps at a time (the scalar float operations per lane) give the same cell.
// The last four may read up to three cells past the row: the grid's padding
// and border row are there.
static int nearestReachedInRow(const cv::Vec3f* pts, const float* dist, int a, int first, int count, float& best) {
  int found = -1;
  int k = 0;
  const cv::Vec3f& pa = pts[a];
#if CV_SIMD128
  const cv::v_float32x4 ax = cv::v_setall_f32(pa[0]), ay = cv::v_setall_f32(pa[1]), az = cv::v_setall_f32(pa[2]);
  const cv::v_float32x4 zero = cv::v_setzero_f32(), inf = cv::v_setall_f32(std::numeric_limits<float>::infinity());
  const cv::v_int32x4 lane(0, 1, 2, 3);
  for (; k < count; k += 4) {
    const int b = first + k;
    const cv::v_float32x4 d = cv::v_load(dist + b);
    cv::v_float32x4 bx, by, bz;
    cv::v_load_deinterleave(pts[b].val, bx, by, bz);
    const cv::v_float32x4 gx = ax - bx, gy = ay - by, gz = az - bz;
    const cv::v_float32x4 gap = gx * gx + gy * gy + gz * gz;  // Vec3f::dot's order
    const cv::v_float32x4 reached = (d >= zero) & (d != inf) &
                                    cv::v_reinterpret_as_f32(lane < cv::v_setall_s32(count - k));
    const cv::v_float32x4 candidate = cv::v_select(reached, gap, inf);  // inf never wins: best starts finite
    const float least = cv::v_reduce_min(candidate);
    if (!(least < best)) continue;
    best = least;
    found = b + __builtin_ctz(static_cast<unsigned>(cv::v_signmask(candidate == cv::v_setall_f32(least))));
  }
#endif
  for (; k < count; ++k) {
    const int b = first + k;
    if (dist[b] < 0 || std::isinf(dist[b])) continue;
    const cv::Vec3f g = pa - pts[b];
    const float gap = g.dot(g);
    if (gap < best) {
      best = gap;
      found = b;
    }
  }
  return found;
}

void GeodesicMapper::bridgeIslands(GeodesicMap& out) {
  // An island (a hand in front of the body, a part cut off by its shadow) is
  // joined to the body by one edge: from its pixel nearest in 3D to a reached
  // pixel within kBridgeReach input pixels. Its distances then continue over
  // the normal edges; what is still unreached gets another round.
  const int w = out.width, h = out.height, stride = out.stride();
  const auto* pts = out.points_padded.ptr<cv::Vec3f>(0);
  auto* dist = out.distance_padded.ptr<float>(0);
  auto* pred = out.predecessor_padded.ptr<int>(0);
  const int reach = std::max(2, kBridgeReach / out.step);
  component_.resize(static_cast<std::size_t>(stride) * static_cast<std::size_t>(h + 2));
  // Unreached cells lie in the mask's box (cells_), and the flood reads a
  // cell's component only when the cell is unreached: the box's rows are
  // all that needs resetting and scanning, in the whole grid's order.
  const auto rows_begin = component_.begin() + static_cast<std::ptrdiff_t>(cells_.y + 1) * stride;
  const auto rows_end = rows_begin + static_cast<std::ptrdiff_t>(cells_.height) * stride;
  for (int round = 0; round < 3; ++round) {
    seeds_.clear();
    std::fill(rows_begin, rows_end, -1);
    int label = 0;
    for (int y = cells_.y; y < cells_.y + cells_.height; ++y) {
      const int row = (y + 1) * stride + cells_.x + 1;
      for (int start = row; start < row + cells_.width; ++start) {
#if CV_SIMD128
        // Most cells are reached (or on an island flooded already): skip
        // them four at a time up to the first that starts a flood. Nothing
        // is flooded between, so it is the cell the scalar scan stops at.
        for (; start + 4 <= row + cells_.width; start += 4) {
          const cv::v_float32x4 magnitude = cv::v_abs(cv::v_load(dist + start));
          const cv::v_int32x4 unflooded = cv::v_load(component_.data() + start) < cv::v_setzero_s32();
          const int starts = cv::v_signmask(
              cv::v_reinterpret_as_s32(magnitude == cv::v_setall_f32(std::numeric_limits<float>::infinity())) & unflooded);
          if (starts != 0) {
            start += __builtin_ctz(static_cast<unsigned>(starts));
            break;
          }
        }
        if (start >= row + cells_.width) break;
#endif
        if (!std::isinf(dist[start]) || component_[static_cast<std::size_t>(start)] >= 0) continue;
        // Flood the island (8-connected, unreached pixels).
        island_.clear();
        island_.push_back(start);
        component_[static_cast<std::size_t>(start)] = label;
        for (std::size_t k = 0; k < island_.size(); ++k) {
          for (const int off : {-1, 1, -stride, stride, -stride - 1, -stride + 1, stride - 1, stride + 1}) {
            const int j = island_[k] + off;
            if (std::isinf(dist[j]) && component_[static_cast<std::size_t>(j)] < 0) {
              component_[static_cast<std::size_t>(j)] = label;
              island_.push_back(j);
            }
          }
        }
        ++label;
        if (island_.size() < kMinIsland) continue;
        float best = std::numeric_limits<float>::max();
        int best_a = -1, best_b = -1;
        const std::size_t sample = std::max<std::size_t>(1, island_.size() / 100);
        for (std::size_t k = 0; k < island_.size(); k += sample) {
          const int a = island_[k];
          const int ax = a % stride - 1, ay = a / stride - 1;
          // The window clipped to the grid: the same cells in the same order.
          const int dx0 = std::max(-reach, -ax), dx1 = std::min(reach, w - 1 - ax);
          for (int dy = std::max(-reach, -ay); dy <= std::min(reach, h - 1 - ay); ++dy) {
            const int b = nearestReachedInRow(pts, dist, a, a + dy * stride + dx0, dx1 - dx0 + 1, best);
            if (b >= 0) {
              best_a = a;
              best_b = b;
            }
          }
        }
        if (best_a < 0) continue;
        if (pts[best_a][2] - pts[best_b][2] > kMaxBridgeBehind) continue;  // a person behind, not a part of this one
        dist[best_a] = dist[best_b] + std::sqrt(best);
        pred[best_a] = best_b;
        seeds_.push_back(best_a);
      }
    }
    if (seeds_.empty()) return;
    run(out);
  }
}

// Relaxes the edges of node i (distance di); `push` enqueues an improved node.
// N (4 or 8) is a constant so the neighbour loop unrolls with the offsets in registers.
#if CV_SIMD128
// Four neighbours at a time, without a branch per edge: whether an edge
// improves its end is close to a coin toss, and the mispredictions were most
// of the Dijkstra's time. Each lane computes what the scalar code below
// computes (the same float operations in the same order: the same distances);
// the improved neighbours are then written and pushed in the scalar order.
// Each lane's bucket (bucketOf: the same division and truncation) is worked
// out here too, off the push's critical path.
template <int N, class Push>
static inline void relax(int i, float di, const cv::Vec3f* pts, float* dist, int* pred,
                         const std::array<int, 8>& offsets, float max_dz, Push&& push) {
  static_assert(N == 4 || N == 8, "4 or 8 neighbours");
  const cv::Vec3f& p = pts[i];
  const cv::v_float32x4 px = cv::v_setall_f32(p[0]), py = cv::v_setall_f32(p[1]), pz = cv::v_setall_f32(p[2]);
  const cv::v_float32x4 vdi = cv::v_setall_f32(di), vmax_dz = cv::v_setall_f32(max_dz);
  const cv::v_float32x4 bucket_width = cv::v_setall_f32(kBucketWidth);
  float nds[N];
  int buckets[N];
  int improved = 0;  // bit k: neighbour k improves
#pragma GCC unroll 2
  for (int g = 0; g < N; g += 4) {
    const int j0 = i + offsets[static_cast<std::size_t>(g)], j1 = i + offsets[static_cast<std::size_t>(g + 1)];
    const int j2 = i + offsets[static_cast<std::size_t>(g + 2)], j3 = i + offsets[static_cast<std::size_t>(g + 3)];
    const cv::v_float32x4 dj(dist[j0], dist[j1], dist[j2], dist[j3]);
    const cv::v_float32x4 dx = cv::v_float32x4(pts[j0][0], pts[j1][0], pts[j2][0], pts[j3][0]) - px;
    const cv::v_float32x4 dy = cv::v_float32x4(pts[j0][1], pts[j1][1], pts[j2][1], pts[j3][1]) - py;
    const cv::v_float32x4 dz = cv::v_float32x4(pts[j0][2], pts[j1][2], pts[j2][2], pts[j3][2]) - pz;
    const cv::v_float32x4 nd = vdi + cv::v_sqrt(dx * dx + dy * dy + dz * dz);
    const cv::v_float32x4 ok = (dj > vdi) & (cv::v_abs(dz) <= vmax_dz) & (nd < dj);
    cv::v_store(nds + g, nd);
    cv::v_store(buckets + g, cv::v_trunc(nd / bucket_width));
    improved |= cv::v_signmask(ok) << g;
  }
  while (improved != 0) {
    const int k = __builtin_ctz(static_cast<unsigned>(improved));
    improved &= improved - 1;
    const int j = i + offsets[static_cast<std::size_t>(k)];
    dist[j] = nds[k];
    pred[j] = i;
    push(j, nds[k], buckets[k]);
  }
}
#else
template <int N, class Push>
static inline void relax(int i, float di, const cv::Vec3f* pts, float* dist, int* pred,
                         const std::array<int, 8>& offsets, float max_dz, Push&& push) {
  const cv::Vec3f& p = pts[i];
#pragma GCC unroll 8
  for (int k = 0; k < N; ++k) {
    const int j = i + offsets[static_cast<std::size_t>(k)];
    const float dj = dist[j];
    // One test for both: off the body (< 0; the padding is off the body too)
    // and at or below di (di + a length >= di >= dj: no improvement, so the
    // sqrt is skipped, exactly). di >= 0, so dj < 0 implies dj <= di.
    if (dj <= di) continue;
    const cv::Vec3f& q = pts[j];
    const float dz = q[2] - p[2];
    if (std::abs(dz) > max_dz) continue;  // a depth step: not the same surface
    const float dx = q[0] - p[0], dy = q[1] - p[1];
    const float nd = di + std::sqrt(dx * dx + dy * dy + dz * dz);
    if (nd < dj) {
      dist[j] = nd;
      pred[j] = i;
      push(j, nd, bucketOf(nd));
    }
  }
}
#endif

void GeodesicMapper::runHeap(GeodesicMap& out) {
  if (neighbourCount() == 4)
    runHeap<4>(out);
  else
    runHeap<8>(out);
}

template <int N>
void GeodesicMapper::runHeap(GeodesicMap& out) {
  const auto* pts = out.points_padded.ptr<cv::Vec3f>(0);
  auto* dist = out.distance_padded.ptr<float>(0);
  auto* pred = out.predecessor_padded.ptr<int>(0);
  const float max_dz = static_cast<float>(params_.geodesic.max_z_dist);
  heap_.clear();
  heap_.reserve(static_cast<std::size_t>(out.body_pixels) * 2 + 16);
  // std::greater on (distance, index): a min-heap.
  const auto cmp = [](const std::pair<float, int>& a, const std::pair<float, int>& b) { return a > b; };
  for (const int seed : seeds_) heap_.emplace_back(dist[seed], seed);
  std::make_heap(heap_.begin(), heap_.end(), cmp);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), cmp);
    const auto [di, i] = heap_.back();
    heap_.pop_back();
    if (di > dist[i]) continue;  // stale entry: i was improved after this push
    relax<N>(i, di, pts, dist, pred, offsets_, max_dz, [&](int j, float nd, int) {
      heap_.emplace_back(nd, j);
      std::push_heap(heap_.begin(), heap_.end(), cmp);
    });
  }
}

void GeodesicMapper::runBuckets(GeodesicMap& out) {
  if (neighbourCount() == 4)
    runBuckets<4>(out);
  else
    runBuckets<8>(out);
}

template <int N>
void GeodesicMapper::runBuckets(GeodesicMap& out) {
  // Distances quantised into 1 mm buckets, popped in bucket order. Inside a
  // bucket the order is arbitrary, so a node may be improved after it was
  // expanded; it is then pushed again and re-expanded (label-correcting), so
  // the result equals Dijkstra's exactly, at the cost of a little rework.
  const auto* pts = out.points_padded.ptr<cv::Vec3f>(0);
  auto* dist = out.distance_padded.ptr<float>(0);
  auto* pred = out.predecessor_padded.ptr<int>(0);
  const float max_dz = static_cast<float>(params_.geodesic.max_z_dist);
  // Entries are appended at a bucket's tail and read from its head: each
  // bucket is visited first in, first out, including nodes pushed into the
  // bucket being visited (edges shorter than a bucket).
  // Entries in one pre-sized array, written by index: no capacity check per push.
  const std::size_t grid = out.distance_padded.total();
  if (entries_.size() < 4 * grid) entries_.resize(4 * grid);  // re-pushes are rare: four per node is ample
  std::size_t used = 0;
  std::size_t top = 0;  // one past the highest used bucket
  if (queued_in_.size() != grid) queued_in_.assign(grid, -1);  // -1 everywhere after every run
  const auto push = [&](int j, float, int bucket) {
    const auto b = static_cast<std::size_t>(bucket);
    // Already waiting in this bucket: that entry reads the improved distance
    // when it is popped, so a second one would only repeat its expansion.
    if (queued_in_[static_cast<std::size_t>(j)] == static_cast<int>(b)) return;
    queued_in_[static_cast<std::size_t>(j)] = static_cast<int>(b);
    if (b >= bucket_head_.size()) {  // grows to the body's extent once
      bucket_head_.resize(b + 256, -1);
      bucket_tail_.resize(b + 256, -1);
    }
    if (used == entries_.size()) entries_.resize(2 * used);  // never seen; correct all the same
    const int e = static_cast<int>(used++);
    entries_[static_cast<std::size_t>(e)] = {j, -1};
    if (bucket_tail_[b] < 0)
      bucket_head_[b] = e;
    else
      entries_[static_cast<std::size_t>(bucket_tail_[b])].next = e;
    bucket_tail_[b] = e;
    top = std::max(top, b + 1);
  };
  std::size_t first = std::numeric_limits<std::size_t>::max();
  for (const int seed : seeds_) {
    push(seed, dist[seed], bucketOf(dist[seed]));
    first = std::min(first, static_cast<std::size_t>(bucketOf(dist[seed])));
  }
  for (std::size_t cur = first; cur < top; ++cur) {
    // relax() may append to this very bucket: read the next link only after it.
    for (int e = bucket_head_[cur]; e >= 0; e = entries_[static_cast<std::size_t>(e)].next) {
      const int i = entries_[static_cast<std::size_t>(e)].node;
      // Stale: improved into a bucket already handled. A node's queued_in_
      // is -1 or its distance's bucket, so this is "bucketOf(dist[i]) != cur"
      // without the division.
      if (queued_in_[static_cast<std::size_t>(i)] != static_cast<int>(cur)) continue;
      queued_in_[static_cast<std::size_t>(i)] = -1;  // improved again after this, it is pushed again
      relax<N>(i, dist[i], pts, dist, pred, offsets_, max_dz, push);
    }
    bucket_head_[cur] = bucket_tail_[cur] = -1;  // empty for the next run
  }
}

}  // namespace opensf
