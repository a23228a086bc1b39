#include "core/segmentation/segmenter.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/mat_fill.h"

namespace opensf {
namespace {

// Person-size limits (metres) for a component to count as a user: wide enough
// for a torso seen edge-on, not as wide or tall as a wall.
constexpr float kMinPersonHeight = 0.4f;
constexpr float kMaxPersonHeight = 2.6f;
constexpr float kMaxPersonWidth = 2.5f;
// A piece split off a user lies within this of its median depth (metres):
// a leg or the legs, not a person a step behind.
constexpr double kSplitPieceDepth = 0.3;

// The first u in [u, end) with a non-zero value, end if none; eight at a
// time across the empty parts of a row.
// (A word's first differing byte is its lowest set bit's: little-endian
// x86, so the count of trailing zero bits / 8 says where, without a byte
// loop whose exit mispredicts at every run end.)
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the byte scans read words little-endian");
// Sixteen at a time first (one compare and one mask of their sign bits),
// then eight: runs of one label are a body's width long.
inline int nextNonZero(const std::uint8_t* labels, int u, int end) {
#if CV_SIMD128
  for (; u + 16 <= end; u += 16) {
    const int zero = cv::v_signmask(cv::v_load(labels + u) == cv::v_setzero_u8());  // bit k: byte k is 0
    if (zero != 0xFFFF) return u + __builtin_ctz(static_cast<unsigned>(~zero));
  }
#endif
  for (; u + 8 <= end; u += 8) {
    std::uint64_t eight;
    std::memcpy(&eight, labels + u, sizeof eight);
    if (eight != 0) return u + __builtin_ctzll(eight) / 8;
  }
  while (u < end && labels[u] == 0) ++u;
  return u;
}

// The last u in [begin, end) with a non-zero value, begin - 1 if none.
inline int lastNonZero(const std::uint8_t* row, int begin, int end) {
  int u = end;
  for (; u - 8 >= begin; u -= 8) {
    std::uint64_t eight;
    std::memcpy(&eight, row + u - 8, sizeof eight);
    if (eight != 0) return u - 1 - __builtin_clzll(eight) / 8;
  }
  while (u > begin && row[u - 1] == 0) --u;
  return u - 1;
}

// The first u in [u, end) whose value is not `value`, end if none.
inline int runEnd(const std::uint8_t* row, int u, int end, std::uint8_t value) {
#if CV_SIMD128
  const cv::v_uint8x16 vvalue = cv::v_setall_u8(value);
  for (; u + 16 <= end; u += 16) {
    const int equal = cv::v_signmask(cv::v_load(row + u) == vvalue);  // bit k: byte k is `value`
    if (equal != 0xFFFF) return u + __builtin_ctz(static_cast<unsigned>(~equal));
  }
#endif
  const std::uint64_t same = 0x0101010101010101ull * value;
  for (; u + 8 <= end; u += 8) {
    std::uint64_t eight;
    std::memcpy(&eight, row + u, sizeof eight);
    if (eight != same) return u + __builtin_ctzll(eight ^ same) / 8;
  }
  while (u < end && row[u] == value) ++u;
  return u;
}

// Grows the box of a mask's non-zero pixels (x0..x1, y0..y1 inclusive) by
// row v, whose non-zero pixels lie in [begin, end).
inline void addRowToBox(const std::uint8_t* row, int v, int begin, int end, int& x0, int& x1, int& y0, int& y1) {
  const int first = nextNonZero(row, begin, end);
  if (first == end) return;
  if (y0 < 0) y0 = v;
  y1 = v;
  x0 = std::min(x0, first);
  x1 = std::max(x1, lastNonZero(row, std::max(first, x1), end));
}

cv::Rect boxOf(int x0, int x1, int y0, int y1) {
  return y0 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

// cv::boundingRect of a mask's non-zero pixels, eight at a time across
// the empty parts of each row (most of a frame is empty).
cv::Rect nonZeroBox(const cv::Mat1b& mask) {
  int x0 = mask.cols, x1 = -1, y0 = -1, y1 = -1;
  for (int y = 0; y < mask.rows; ++y) addRowToBox(mask.ptr<std::uint8_t>(y), y, 0, mask.cols, x0, x1, y0, y1);
  return boxOf(x0, x1, y0, y1);
}

// The points of pixels [u, stop) of one row that have a reading (X = rx * z,
// Y = ry * z, z = mm / 1000), appended at `point`, which is advanced. Four at
// a time where all four have one (the inside of a body), as the scalar code
// computes them: the same floats.
inline void backProjectRun(const std::uint16_t* d, const float* rx, float ry, int u, int stop,
                           Eigen::Vector3f*& point) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are packed float triples");
  int k = u;
#if CV_SIMD128
  const cv::v_float32x4 mm = cv::v_setall_f32(0.001f), vry = cv::v_setall_f32(ry);
  for (; k + 4 <= stop; k += 4) {
    const cv::v_uint32x4 raw = cv::v_load_expand(d + k);
    if (cv::v_check_all(raw != cv::v_setzero_u32())) {
      const cv::v_float32x4 z = cv::v_cvt_f32(cv::v_reinterpret_as_s32(raw)) * mm;
      cv::v_store_interleave(point->data(), cv::v_load(rx + k) * z, vry * z, z);
      point += 4;
      continue;
    }
    for (int j = k; j < k + 4; ++j) {
      if (d[j] == 0) continue;
      const float z = d[j] * 0.001f;
      *point++ = {rx[j] * z, ry * z, z};
    }
  }
#endif
  for (; k < stop; ++k) {
    if (d[k] == 0) continue;
    const float z = d[k] * 0.001f;
    *point++ = {rx[k] * z, ry * z, z};
  }
}

// The pixels of [u, stop) of a depth row with a reading: how many (added to
// `count`) and the sum of their u (added to `sum_u`). Integers, so eight at
// a time gives the same sums.
inline void countReadings(const std::uint16_t* d, int u, int stop, int& count, long long& sum_u) {
  int k = u;
#if CV_SIMD128
  if (stop - k >= 16) {
    const cv::v_uint16x8 zero = cv::v_setzero_u16();
    const cv::v_uint32x4 eight = cv::v_setall_u32(8);
    cv::v_uint32x4 counts = cv::v_setzero_u32(), sums = cv::v_setzero_u32();
    cv::v_uint32x4 lo_u(k, k + 1, k + 2, k + 3), hi_u(k + 4, k + 5, k + 6, k + 7);
    for (; k + 8 <= stop; k += 8) {
      cv::v_uint32x4 lo, hi;  // 0xFFFF where there is a reading, else 0
      cv::v_expand(cv::v_load(d + k) != zero, lo, hi);
      counts += cv::v_shr<15>(lo) + cv::v_shr<15>(hi);
      sums += (lo_u & lo) + (hi_u & hi);  // u < 65536: the 16-bit mask keeps it whole
      lo_u += eight;
      hi_u += eight;
    }
    count += static_cast<int>(cv::v_reduce_sum(counts));
    sum_u += cv::v_reduce_sum(sums);
  }
#endif
  for (; k < stop; ++k) {
    const int has = d[k] != 0;
    count += has;
    sum_u += has * k;
  }
}

// Pixels [u, stop) of a run of one user: map = id and (when given) mask =
// 255 where the depth has a reading, else 0. Sixteen at a time, the last
// sixteen overlapping the ones before (the same values again), as one
// compare per pixel that GCC cut into short vectors and scalar ends.
inline void writeRun(const std::uint16_t* d, int u, int stop, std::uint8_t id, std::uint8_t* map, std::uint8_t* mask) {
  int k = u;
#if CV_SIMD128
  if (stop - u >= 16) {
    const cv::v_uint16x8 zero = cv::v_setzero_u16();
    const cv::v_uint8x16 vid = cv::v_setall_u8(id);
    for (; k < stop; k += 16) {
      k = std::min(k, stop - 16);
      const cv::v_uint8x16 has = ~cv::v_pack(cv::v_load(d + k) == zero, cv::v_load(d + k + 8) == zero);
      cv::v_store(map + k, has & vid);
      if (mask) cv::v_store(mask + k, has);
    }
  }
#endif
  for (; k < stop; ++k) {
    map[k] = d[k] != 0 ? id : std::uint8_t{0};
    if (mask) mask[k] = d[k] != 0 ? 255 : 0;
  }
}

// Zeroes `rect` of `m` (a view: no allocation).
void clearRect(cv::Mat1b& m, cv::Rect rect) {
  rect &= cv::Rect(0, 0, m.cols, m.rows);
  if (rect.empty()) return;
  cv::Mat1b view = m(rect);
  fillMat(view, std::uint8_t{0});
}

}  // namespace

void Segmenter::clearOutput(cv::Mat1b& image, const Written& written, cv::Rect keep) {
  if (image.data != written.buffer.data || image.size() != written.buffer.size() || image.step != written.buffer.step) {
    fillMat(image, std::uint8_t{0});
    return;
  }
  forEachPieceOutside(written.area, keep, [&](cv::Rect piece) { clearRect(image, piece); });
}

int Segmenter::gapFor(int width) { return std::max(4, width / 50); }

SegmenterState SegmenterState::clone() const {
  SegmenterState copy;
  copy.background = background.clone();
  copy.user_map = user_map.clone();
  copy.next_id = next_id;
  copy.user_id = user_id;
  return copy;
}

void Segmenter::setParams(const Params& params) {
  background_.setParams(params.background);
  params_ = params;
  const int k = params.segmentation.eroding_size;
  kernel_ = k > 1 ? cv::getStructuringElement(cv::MORPH_RECT, {k, k}) : cv::Mat();
}

void Segmenter::reset() {
  background_.reset();
  previous_map_.release();
  next_id_ = 1;
  previous_user_id_ = 0;
}

SegmenterState Segmenter::saveState() const {
  SegmenterState state;
  state.background = background_.saveState();
  state.user_map = previous_map_.clone();
  state.next_id = next_id_;
  state.user_id = previous_user_id_;
  return state;
}

void Segmenter::restoreState(const SegmenterState& state) {
  background_.restoreState(state.background);
  // A buffer of its own, not shared with the saved state (which stays as
  // saved: it may be restored again).
  previous_map_ = state.user_map.clone();
  next_id_ = state.next_id;
  previous_user_id_ = state.user_id;
}

cv::Rect Segmenter::thresholdAgainstBackground(const cv::Mat1w& depth, const cv::Mat1w& background,
                                               cv::Mat1b& fg) const {
  const int threshold_mm = static_cast<int>(std::lround(params_.segmentation.threshold * 1000.0));
  const bool have_background = !background.empty() && background.size() == depth.size();
  const auto thr = static_cast<std::uint16_t>(std::clamp(threshold_mm, 0, 65535));
  // The box of the foreground, found on the way (nonZeroBox's, without a
  // second pass over the frame).
  int x0 = depth.cols, x1 = -1, y0 = -1, y1 = -1;
  for (int v = 0; v < depth.rows; ++v) {
    const auto* d = depth.ptr<std::uint16_t>(v);
    auto* f = fg.ptr<std::uint8_t>(v);
    if (!have_background) {
      for (int u = 0; u < depth.cols; ++u) f[u] = d[u] != 0 ? 255 : 0;
      addRowToBox(f, v, 0, depth.cols, x0, x1, y0, y1);
      continue;
    }
    const auto* b = background.ptr<std::uint16_t>(v);
    // A background pixel with no reading cannot mask anything (the manual's
    // frames are background-removed: their zeros mean "never seen").
    int u = 0;
    int first = -1, last = -1;  // the first and last 16-pixel blocks with foreground
#if CV_SIMD128
    int read_first = -1, read_last = -1;  // the first and last 32-pixel blocks that read the background
    constexpr int kAhead = 4;
    // 16 pixels at a time: GCC does not vectorise the scalar loop below for
    // the baseline x86-64 target (no unsigned 16-bit compare in SSE2).
    // Written as its negation, "no reading, or a background reading within
    // the threshold", which SSE2 has few instructions for: OpenCV's u16
    // subtraction saturates, so |d - b| - thr is 0 exactly when |d - b| <=
    // thr (no unsigned compare needed), and a 0 / -1 mask packs to bytes in
    // one signed pack.
    const cv::v_uint16x8 zero = cv::v_setzero_u16(), vthr = cv::v_setall_u16(thr);
    const auto notFore8 = [&](int at) {
      const cv::v_uint16x8 dv = cv::v_load(d + at), bv = cv::v_load(b + at);
      const cv::v_uint16x8 over = ((dv - bv) | (bv - dv)) - vthr;
      return cv::v_reinterpret_as_s16((dv == zero) | (~(bv == zero) & (over == zero)));
    };
    const auto block16 = [&](int at) {
      const cv::v_uint8x16 fore = ~cv::v_reinterpret_as_u8(cv::v_pack(notFore8(at), notFore8(at + 8)));
      cv::v_store(f + at, fore);
      if (cv::v_check_any(fore)) {
        if (first < 0) first = at;
        last = at;
      }
    };
    // Where the frame has no reading at all, 32 pixels (one 64-byte line of
    // the background) are no foreground without reading the background: a
    // background-removed frame is mostly that, and the background is cold.
    for (; u + 32 <= depth.cols; u += 32) {
      const cv::v_uint16x8 any = cv::v_load(d + u) | cv::v_load(d + u + 8) | cv::v_load(d + u + 16) | cv::v_load(d + u + 24);
      if (!cv::v_check_any(any != zero)) {
        cv::v_store(f + u, cv::v_setzero_u8());
        cv::v_store(f + u + 16, cv::v_setzero_u8());
        continue;
      }
      block16(u);
      block16(u + 16);
      if (read_first < 0) read_first = u;
      read_last = u;
    }
    for (; u + 16 <= depth.cols; u += 16) block16(u);
    // The background lines this row read, kAhead rows down, asked for now:
    // a body's readings lie about where they lay a few rows up, and the
    // background is cold (the frame's decode evicted it), so its loads
    // stalled the pass. (A hint only: the values are the same.)
    if (read_first >= 0 && v + kAhead < depth.rows) {
      const auto* ahead = background.ptr<std::uint16_t>(v + kAhead);
      for (int at = read_first; at <= read_last; at += 32) __builtin_prefetch(ahead + at);
    }
#endif
    const int tail = u;
    for (; u < depth.cols; ++u) {
      const std::uint16_t diff = d[u] > b[u] ? d[u] - b[u] : b[u] - d[u];
      const bool fore = (d[u] != 0) & ((b[u] == 0) | (diff > thr));
      f[u] = static_cast<std::uint8_t>(-static_cast<int>(fore));
    }
    if (first < 0) first = tail;
    const int end = tail < depth.cols ? depth.cols : last + 16;  // (a tail: scanned too)
    if (first < end) addRowToBox(f, v, first, end, x0, x1, y0, y1);
  }
  return boxOf(x0, x1, y0, y1);
}

namespace {

// The filters below take their window size as a template argument K too:
// K = 0 reads it from the argument, a K > 0 (the defaults' 3) is the same
// code with the window's loop unrolled (its counter and branch were most of
// the instructions).

// out[u] = the minimum of r[u], ..., r[u + k - 1] for u in [x0, x1); 16 at a
// time when there are 16 (out never aliases r).
template <int K>
inline void windowMinima(const std::uint8_t* r, int k_any, int x0, int x1, std::uint8_t* out) {
  const int k = K > 0 ? K : k_any;
  int u = x0;
#if CV_SIMD128
  if (x1 - x0 >= 16) {
    for (; u < x1; u += 16) {
      u = std::min(u, x1 - 16);  // the last block overlaps the one before it: the same values again
      cv::v_uint8x16 m = cv::v_load(r + u);
      for (int dx = 1; dx < k; ++dx) m = cv::v_min(m, cv::v_load(r + u + dx));
      cv::v_store(out + u, m);
    }
  }
#endif
  for (; u < x1; ++u) {
    std::uint8_t m = r[u];
    for (int dx = 1; dx < k; ++dx) m = std::min(m, r[u + dx]);
    out[u] = m;
  }
}

// out[u] = the minimum of rows[0][u], ..., rows[n - 1][u] for u in [x0, x1).
template <int K>
inline void rowMinima(const std::array<const std::uint8_t*, 16>& rows, int n_any, int x0, int x1, std::uint8_t* out) {
  const int n = K > 0 ? K : n_any;
  int u = x0;
#if CV_SIMD128
  if (x1 - x0 >= 16) {
    for (; u < x1; u += 16) {
      u = std::min(u, x1 - 16);
      cv::v_uint8x16 m = cv::v_setall_u8(255);
      for (int j = 0; j < n; ++j) m = cv::v_min(m, cv::v_load(rows[static_cast<std::size_t>(j)] + u));
      cv::v_store(out + u, m);
    }
  }
#endif
  for (; u < x1; ++u) {
    std::uint8_t m = 255;
    for (int j = 0; j < n; ++j) m = std::min(m, rows[static_cast<std::size_t>(j)][u]);
    out[u] = m;
  }
}

// One row of cv::medianBlur (k x k) of a 0/255 image of width w, from its k
// window rows (clamped at the image's top and bottom): the median is 255
// exactly when most of the window is, so it is a count, separable and
// vectorisable, instead of a sort per pixel. `col` has room for w + 2 (k / 2)
// counts and points at the first column's.
template <int K>
inline void binaryMedianRow(const std::array<const std::uint8_t*, 16>& rows, int k_any, int w, std::uint8_t* col,
                            std::uint8_t* out) {
  const int k = K > 0 ? K : k_any;
  const int a = k / 2;
  const int majority = k * k / 2;  // 255 when more than this many are 255
  const int simd_end = w >= 16 ? w : 0;  // 16 at a time when there are 16 (outputs never alias inputs)
  int u = 0;
#if CV_SIMD128
  // The k rows' counts summed in registers, 16 columns at a time (no
  // unsigned byte compare in SSE2 for GCC to vectorise the loop with).
  for (; u < simd_end; u += 16) {
    u = std::min(u, w - 16);  // the last block overlaps the one before it: the same values again
    cv::v_uint8x16 count = cv::v_setzero_u8();
    for (int j = 0; j < k; ++j)  // count - 0xFF = count + 1 where the pixel is set
      count = cv::v_sub_wrap(count, cv::v_load(rows[static_cast<std::size_t>(j)] + u) != cv::v_setzero_u8());
    cv::v_store(col + u, count);
  }
#endif
  for (; u < w; ++u) {
    int count = 0;
    for (int j = 0; j < k; ++j) count += rows[static_cast<std::size_t>(j)][u] != 0;
    col[u] = static_cast<std::uint8_t>(count);
  }
  for (int j = 1; j <= a; ++j) {  // the replicated border
    col[-j] = col[0];
    col[w - 1 + j] = col[w - 1];
  }
  u = 0;
#if CV_SIMD128
  // The window's k column counts summed in registers, 16 pixels at a time.
  const cv::v_uint8x16 vmajority = cv::v_setall_u8(static_cast<std::uint8_t>(majority));
  for (; u < simd_end; u += 16) {
    u = std::min(u, w - 16);
    cv::v_uint8x16 sum = cv::v_load(col + u - a);
    for (int dx = 1 - a; dx <= a; ++dx) sum = cv::v_add_wrap(sum, cv::v_load(col + u + dx));
    cv::v_store(out + u, sum > vmajority);
  }
#endif
  for (; u < w; ++u) {
    int sum = 0;
    for (int dx = -a; dx <= a; ++dx) sum += col[u + dx];
    out[u] = sum > majority ? 255 : 0;
  }
}

}  // namespace

void Segmenter::erodeAndMedian(cv::Mat1b& fg, cv::Rect roi) {
  // The erosion: cv::erode with a k x k rectangle (anchor at the centre, the
  // image border never erodes), as two separable minimum passes; cv::erode
  // builds a filter engine, with its allocations, on every call. Then the
  // median of the eroded box (cv::medianBlur of that view: its border
  // replicated at the box's edges). Row by row through two rings of rows
  // that stay in the L1 cache, instead of two 640x480 planes written and
  // read again (in the box): an output row is written over its input once
  // every window that reads that input row has had it (the horizontal
  // minima are taken before), so the result is the same.
  const int ke = kernel_.empty() ? 1 : params_.segmentation.eroding_size;  // 1: no erosion
  const int km = std::max(1, params_.segmentation.median_blur_size);         // 1: no median
  const int w = fg.cols, h = fg.rows, ae = ke / 2, am = km / 2;
  const int x0 = roi.x, x1 = roi.x + roi.width;
  constexpr int kRing = 16;  // more rows than the largest window (15)
  if (ring_.rows != 2 * kRing || ring_.cols != w) ring_.create(2 * kRing, w);  // minima by frame row, eroded rows by box row
  row_.assign(static_cast<std::size_t>(w + 2 * ke), 255);  // 255 beyond the border: it never wins a minimum
  column_counts_.resize(static_cast<std::size_t>(roi.width + 2 * am));
  // The columns the horizontal windows of [x0, x1) read, inside the frame.
  const int c0 = std::max(0, x0 - ae), c1 = std::min(w, x1 - ae + ke - 1);
  const std::uint8_t* r = row_.data() + ke - ae;  // r[u + dx]: column u - ae + dx
  int next_minima = std::max(0, roi.y - ae);       // the next frame row whose horizontal minima are due
  int next_eroded = 0;                             // the next box row to erode
  std::array<const std::uint8_t*, 16> rows{};
  for (int v = 0; v < roi.height; ++v) {
    for (const int last = std::min(roi.height - 1, v + am); next_eroded <= last; ++next_eroded) {
      const int y = roi.y + next_eroded;
      std::uint8_t* eroded = ring_.ptr<std::uint8_t>(kRing + next_eroded % kRing);
      if (ke == 1) {
        std::copy(fg.ptr<std::uint8_t>(y) + x0, fg.ptr<std::uint8_t>(y) + x1, eroded + x0);
        continue;
      }
      const int first_row = std::max(0, y - ae), end_row = std::min(h, y - ae + ke);  // the window's rows in the frame
      for (; next_minima < end_row; ++next_minima) {
        const auto* in = fg.ptr<std::uint8_t>(next_minima);
        std::copy(in + c0, in + c1, row_.data() + ke + c0);
        std::uint8_t* minima = ring_.ptr<std::uint8_t>(next_minima % kRing);
        if (ke == 3)
          windowMinima<3>(r, ke, x0, x1, minima);
        else
          windowMinima<0>(r, ke, x0, x1, minima);
      }
      int n = 0;
      for (int yy = first_row; yy < end_row; ++yy) rows[static_cast<std::size_t>(n++)] = ring_.ptr<std::uint8_t>(yy % kRing);
      if (n == 3)  // (fewer at the frame's top and bottom)
        rowMinima<3>(rows, n, x0, x1, eroded);
      else
        rowMinima<0>(rows, n, x0, x1, eroded);
    }
    std::uint8_t* out = fg.ptr<std::uint8_t>(roi.y + v) + x0;
    if (km == 1) {
      const std::uint8_t* eroded = ring_.ptr<std::uint8_t>(kRing + v % kRing) + x0;
      std::copy(eroded, eroded + roi.width, out);
      continue;
    }
    for (int dy = -am; dy <= am; ++dy)
      rows[static_cast<std::size_t>(dy + am)] =
          ring_.ptr<std::uint8_t>(kRing + std::clamp(v + dy, 0, roi.height - 1) % kRing) + x0;
    if (km == 3)
      binaryMedianRow<3>(rows, km, roi.width, column_counts_.data() + am, out);
    else
      binaryMedianRow<0>(rows, km, roi.width, column_counts_.data() + am, out);
  }
}

bool Segmenter::personSized(const std::vector<cv::Point>& contour, const cv::Mat1b& foreground,
                            const cv::Mat1w& depth, const CameraIntrinsics& camera, double& median_z) {
  // The median depth of the component's own pixels (sampled on a grid over
  // its box) sizes it in metres. Not the outline's: edge pixels often read
  // the background behind a thin limb, and a side view is mostly edge.
  const cv::Rect box = cv::boundingRect(contour);
  scratch_.clear();
  const int step = std::max(1, static_cast<int>(std::sqrt(box.area() / 400.0)));
  for (int y = box.y; y < box.y + box.height; y += step) {
    const auto* f = foreground.ptr<std::uint8_t>(y);
    const auto* d = depth.ptr<std::uint16_t>(y);
    for (int x = box.x; x < box.x + box.width; x += step)
      if (f[x] && d[x]) scratch_.push_back(d[x]);
  }
  if (scratch_.empty()) return false;
  auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(scratch_.size() / 2);
  std::nth_element(scratch_.begin(), mid, scratch_.end());
  const double z = *mid * 0.001;
  median_z = z;
  const double width = box.width * z / camera.fx, height = box.height * z / camera.fy;
  return height >= kMinPersonHeight && height <= kMaxPersonHeight && width <= kMaxPersonWidth;
}

void Segmenter::assignIds(int n) {
  // Greedy by overlap with the previous map: the pair sharing most pixels
  // keeps its id first. n is small (people in view), so the O(n^2 * 256)
  // search is cheaper than sorting pairs.
  std::array<bool, 256> used{};
  std::array<bool, kMaxUsers> done{};
  for (int round = 0; round < n; ++round) {
    int best = 0, best_c = -1, best_id = 0;
    for (int c = 0; c < n; ++c) {
      if (done[static_cast<std::size_t>(c)]) continue;
      for (int id = 1; id < 256; ++id)
        if (!used[static_cast<std::size_t>(id)] && overlap_[static_cast<std::size_t>(c)][static_cast<std::size_t>(id)] > best) {
          best = overlap_[static_cast<std::size_t>(c)][static_cast<std::size_t>(id)];
          best_c = c;
          best_id = id;
        }
    }
    if (best_c < 0) break;
    used[static_cast<std::size_t>(best_id)] = true;
    done[static_cast<std::size_t>(best_c)] = true;
    candidates_[static_cast<std::size_t>(best_c)].id = best_id;
  }
  // A piece split off a user this frame (a leg cut off by the shadow between
  // the legs walking side-on, the legs below forearms crossed in front of
  // the belly): most of its pixels were that user's last frame, whose id
  // another piece kept, and it lies at that piece's depth (a person passing
  // behind, where the user stood a frame ago, does not). It stays that user.
  joined_.fill(-1);
  for (int c = 0; c < n; ++c) {
    if (done[static_cast<std::size_t>(c)]) continue;
    const auto& overlap = overlap_[static_cast<std::size_t>(c)];
    const auto most = std::max_element(overlap.begin() + 1, overlap.end());
    if (*most == 0 || 2 * *most < candidates_[static_cast<std::size_t>(c)].pixels) continue;
    const int id = static_cast<int>(most - overlap.begin());
    for (int m = 0; m < n; ++m) {
      if (!done[static_cast<std::size_t>(m)] || candidates_[static_cast<std::size_t>(m)].id != id) continue;
      if (std::abs(median_z_[static_cast<std::size_t>(m)] - median_z_[static_cast<std::size_t>(c)]) < kSplitPieceDepth) {
        joined_[static_cast<std::size_t>(c)] = m;
        candidates_[static_cast<std::size_t>(c)].id = id;
      }
      break;  // matched ids are unique
    }
  }
  for (int c = 0; c < n; ++c) {
    if (done[static_cast<std::size_t>(c)] || joined_[static_cast<std::size_t>(c)] >= 0) continue;
    while (used[static_cast<std::size_t>(next_id_)]) next_id_ = next_id_ % 255 + 1;
    candidates_[static_cast<std::size_t>(c)].id = next_id_;
    used[static_cast<std::size_t>(next_id_)] = true;
    next_id_ = next_id_ % 255 + 1;
  }
}

void Segmenter::attachParts(const UserInfo& user, const UserSegment& out, const cv::Mat1w& depth,
                            const CameraIntrinsics& camera) {
  // A hand in front of the body is often cut off the silhouette by its own
  // depth shadow: small outlines (too small to be a user) within a few pixels
  // of the tracked user's outline are part of that user. Without a background
  // (partOfUserWithoutBackground) the outlines near a user are also walls and
  // furniture split off at depth edges, and the user's own head or arm cut off
  // at a self-occlusion step.
  const bool without_background = background_.method() == BackgroundMethod::None;
  const auto& outline = out.contours[static_cast<std::size_t>(user.contour)];
  const int gap = gapFor(out.foreground.cols);
  const cv::Rect reach(user.box.x - gap, user.box.y - gap, user.box.width + 2 * gap, user.box.height + 2 * gap);
  std::uint8_t label = 0;
  // This frame's candidates come first in the table; entries after them are
  // stale (an earlier frame's) and may name the same contour index.
  for (int c = 0; c < kMaxUsers && label == 0; ++c)
    if (candidates_[static_cast<std::size_t>(c)].contour == user.contour) label = static_cast<std::uint8_t>(c + 1);
  const std::size_t outline_stride = std::max<std::size_t>(1, outline.size() / 400);
  for (std::size_t i = 0; i < out.contours.size(); ++i) {
    const auto& part = out.contours[i];
    if (is_candidate_[i] || part.size() < 8) continue;
    const cv::Rect part_box = cv::boundingRect(part);
    if ((part_box & reach).empty()) continue;
    const std::size_t part_stride = std::max<std::size_t>(1, part.size() / 64);
    bool near = false;
    for (std::size_t a = 0; a < part.size() && !near; a += part_stride)
      for (std::size_t b = 0; b < outline.size() && !near; b += outline_stride) {
        const cv::Point d = part[a] - outline[b];
        near = d.x * d.x + d.y * d.y <= gap * gap;
      }
    if (near && without_background && !partOfUserWithoutBackground(user, label, part, out, depth, camera)) near = false;
    if (!near) continue;
    filler_.fill(labels_, part, label);
    if (attached_count_ < kMaxUsers) {
      attached_[static_cast<std::size_t>(attached_count_++)] = static_cast<int>(i);
      attached_box_ |= part_box;
    }
  }
}

void Segmenter::process(const cv::Mat1w& depth, const CameraIntrinsics& camera, UserSegment& out) {
  // out.contours is not cleared here: the tracer resizes it and refills
  // the inner vectors, which keep their capacity from the last frame.
  out.users.clear();
  out.points.clear();
  out.user_id = 0;
  out.user_pixels = 0;
  out.centroid = {0, 0};
  out.user_box = {};
  out.floor = {};
  if (depth.empty()) {
    out.contours.clear();
    out.foreground.release();
    out.user_map.release();
    out.user_mask.release();
    return;
  }
  const int w = depth.cols, h = depth.rows;
  rays_.build(camera, w, h);
  out.foreground.create(h, w);
  out.user_map.create(h, w);
  out.user_mask.create(h, w);

  const cv::Mat1w& background = background_.update(depth);
  cv::Rect roi;  // the foreground's box
  if (background_.method() == BackgroundMethod::None) {
    foregroundWithoutBackground(depth, out);
    roi = nonZeroBox(out.foreground);
  } else {
    roi = thresholdAgainstBackground(depth, background, out.foreground);
  }

  // Erode, median and contours only where there is foreground: its bounding
  // box plus the filters' reach. Both filters turn an all-zero window into
  // zero, and the box's margin is zero too, so the result is the whole
  // frame's, bit for bit, at a fraction of the cost (a person is a small part
  // of the frame).
  const int median = params_.segmentation.median_blur_size;
  const cv::Rect frame_rect(0, 0, w, h);
  if (!roi.empty()) {
    const int pad = std::max(kernel_.cols, 1) / 2 + std::max(median, 1) / 2 + 2;
    roi = cv::Rect(roi.x - pad, roi.y - pad, roi.width + 2 * pad, roi.height + 2 * pad) & frame_rect;
  }
  if (!roi.empty()) {
    // Erode (a defined rectangle: the 2012 kernel was uninitialised), then median.
    if (!kernel_.empty() || median > 1) erodeAndMedian(out.foreground, roi);
    cv::Mat1b fg = out.foreground(roi);
    tracer_.trace(fg, roi.tl(), out.contours);
  } else {
    tracer_.trace(cv::Mat1b(), {0, 0}, out.contours);  // none; their buffers are kept
  }
  // The manual ignores contours shorter than W*H/contours_factor points; a
  // person seen side-on at 3 m has an outline of about that length, so the
  // minimum applies to the area the contour encloses instead (pixels).
  const double min_area =
      static_cast<double>(w) * h / static_cast<double>(std::max(1, params_.segmentation.contours_factor));
  int n = 0;
  pieces_count_ = 0;
  is_candidate_.assign(out.contours.size(), 0);
  // Labels are only ever filled inside the foreground's box (the contours
  // lie in it), so clearing the last frame's box leaves the frame zero.
  if (labels_.size() != depth.size()) {
    labels_.create(h, w);
    labels_dirty_ = frame_rect;
  }
  clearRect(labels_, labels_dirty_);
  labels_dirty_ = roi;
  for (int i = 0; i < static_cast<int>(out.contours.size()) && n < kMaxUsers; ++i) {
    const auto& contour = out.contours[static_cast<std::size_t>(i)];
    double median_z = 0;
    if (cv::contourArea(contour) < min_area || !personSized(contour, out.foreground, depth, camera, median_z)) continue;
    filler_.fill(labels_, contour, static_cast<std::uint8_t>(n + 1));
    bool on_floor = false;
    if (background_.method() == BackgroundMethod::None && out.floor.found) {
      // Without a background, walls, furniture and floor remnants are components
      // too: only a person's shape above the floor makes a user.
      const PersonShape shape = person_test_.measure(labels_, static_cast<std::uint8_t>(n + 1), cv::boundingRect(contour),
                                                     depth, rays_, camera, out.floor);
      if (!PersonTest::isPerson(shape)) {
        filler_.fill(labels_, contour, 0);
        if (pieces_count_ < kMaxUsers) pieces_[static_cast<std::size_t>(pieces_count_++)] = {i, shape};
        continue;
      }
      on_floor = PersonTest::onFloor(shape);
    }
    is_candidate_[static_cast<std::size_t>(i)] = 1;
    candidates_[static_cast<std::size_t>(n)] = UserInfo{.contour = i, .on_floor = on_floor};
    overlap_[static_cast<std::size_t>(n)].fill(0);
    sum_u_[static_cast<std::size_t>(n)] = sum_v_[static_cast<std::size_t>(n)] = 0;
    median_z_[static_cast<std::size_t>(n)] = median_z;
    ++n;
  }
  if (background_.method() == BackgroundMethod::None) n = joinStackedPieces(out, n);

  // Only the union of the outlines' boxes can hold a user pixel.
  cv::Rect area;
  for (std::size_t i = 0; i < out.contours.size(); ++i)
    if (is_candidate_[i]) area |= cv::boundingRect(out.contours[i]);
  area = area.empty() ? cv::Rect() : cv::Rect(area.x - gapFor(w), area.y - gapFor(w), area.width + 2 * gapFor(w),
                                              area.height + 2 * gapFor(w)) & cv::Rect(0, 0, w, h);
  // One pass: pixels, centroid and overlap with last frame's ids per
  // candidate. Unlabelled pixels are skipped eight at a time; a run of one
  // label is cut into runs of one previous id, each summed in one tight loop
  // (integers: the same sums exactly).
  const bool have_previous = previous_map_.size() == depth.size();
  for (int v = area.y; v < area.y + area.height && n > 0; ++v) {
    const auto* l = labels_.ptr<std::uint8_t>(v);
    const auto* d = depth.ptr<std::uint16_t>(v);
    const auto* prev = have_previous ? previous_map_.ptr<std::uint8_t>(v) : nullptr;
    const int end = area.x + area.width;
    for (int u = nextNonZero(l, area.x, end); u < end;) {
      const std::uint8_t label = l[u];
      const auto c = static_cast<std::size_t>(label - 1);
      const int stop = runEnd(l, u, end, label);
      // Pixels with a reading, their u sum, and (per sub-run of one previous id) the overlap.
      long long count = 0, sum_u = 0;
      while (u < stop) {
        const int sub_end = prev ? std::min(stop, runEnd(prev, u, stop, prev[u])) : stop;
        int sub_count = 0;
        countReadings(d, u, sub_end, sub_count, sum_u);
        if (prev) overlap_[c][prev[u]] += sub_count;
        count += sub_count;
        u = sub_end;
      }
      candidates_[c].pixels += static_cast<int>(count);
      sum_u_[c] += static_cast<double>(sum_u);
      sum_v_[c] += static_cast<double>(count * v);
      u = nextNonZero(l, stop, end);
    }
  }
  assignIds(n);
  id_of_label_.fill(0);
  // A joined piece's pixels count for the user it joined (its outline stays
  // its own: contours are the image's).
  for (int c = 0; c < n; ++c) {
    const int m = joined_[static_cast<std::size_t>(c)];
    if (m < 0) continue;
    auto& piece = candidates_[static_cast<std::size_t>(c)];
    candidates_[static_cast<std::size_t>(m)].pixels += piece.pixels;
    candidates_[static_cast<std::size_t>(m)].on_floor |= piece.on_floor;
    sum_u_[static_cast<std::size_t>(m)] += sum_u_[static_cast<std::size_t>(c)];
    sum_v_[static_cast<std::size_t>(m)] += sum_v_[static_cast<std::size_t>(c)];
    id_of_label_[static_cast<std::size_t>(c + 1)] = piece.id;
  }
  for (int c = 0; c < n; ++c) {
    auto& info = candidates_[static_cast<std::size_t>(c)];
    if (joined_[static_cast<std::size_t>(c)] >= 0) continue;
    id_of_label_[static_cast<std::size_t>(c + 1)] = info.pixels > 0 ? info.id : 0;
    if (info.pixels == 0) continue;
    info.box = cv::boundingRect(out.contours[static_cast<std::size_t>(info.contour)]);
    for (int p = 0; p < n; ++p)
      if (joined_[static_cast<std::size_t>(p)] == c)
        info.box |= cv::boundingRect(out.contours[static_cast<std::size_t>(candidates_[static_cast<std::size_t>(p)].contour)]);
    info.centroid = {static_cast<float>(sum_u_[static_cast<std::size_t>(c)] / info.pixels),
                     static_cast<float>(sum_v_[static_cast<std::size_t>(c)] / info.pixels)};
    out.users.push_back(info);
  }
  // Largest by area, not by outline length: a ragged small blob can have a long outline.
  std::sort(out.users.begin(), out.users.end(),
            [](const UserInfo& a, const UserInfo& b) { return a.pixels != b.pixels ? a.pixels > b.pixels : a.id < b.id; });
  const UserInfo* tracked = nullptr;
  if (params_.segmentation.user == 0 && background_.method() == BackgroundMethod::None) {
    tracked = chooseWithoutBackground(out.users);
  } else if (params_.segmentation.user == 0) {
    if (!out.users.empty()) tracked = &out.users.front();
  } else {
    for (const auto& info : out.users)
      if (info.id == params_.segmentation.user) tracked = &info;
  }
  attached_count_ = 0;
  attached_box_ = {};
  if (tracked) {
    out.user_id = tracked->id;
    out.centroid = tracked->centroid;
    attachParts(*tracked, out, depth, camera);
    // An attached part can reach beyond the users' area (it need only come
    // near the outline): the passes below cover it whole.
    area |= attached_box_;
    if (background_.method() != BackgroundMethod::None) {
      const cv::Rect grown = growUser(*tracked, out, depth, background);
      area |= grown;
      labels_dirty_ |= grown;
    }
  }

  const auto tracked_id = static_cast<std::uint8_t>(out.user_id);
  // Zero outside `area` (what is left of the last frame's); inside it each
  // row is cleared just before its runs are written, while its lines are
  // in the cache (a clear of the whole area first was evicted by the point
  // cloud's writes before the runs came: every line missed twice).
  const cv::Rect rows_cleared = n > 0 ? area : cv::Rect();
  clearOutput(out.user_map, written_map_, rows_cleared);
  clearOutput(out.user_mask, written_mask_, rows_cleared);
  out.points.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));  // once: then never grows
  for (int v = area.y; v < area.y + area.height && n > 0; ++v) {
    const auto* l = labels_.ptr<std::uint8_t>(v);
    const auto* d = depth.ptr<std::uint16_t>(v);
    auto* map = out.user_map.ptr<std::uint8_t>(v);
    auto* mask = out.user_mask.ptr<std::uint8_t>(v);
    const float ry = rays_.ry(v);
    std::memset(map + area.x, 0, static_cast<std::size_t>(area.width));
    std::memset(mask + area.x, 0, static_cast<std::size_t>(area.width));
    // Unlabelled pixels are nobody: zero in the map and the mask.
    // Along a run of one label the id is one value, so the map and the mask
    // are plain (vectorised) selects on "has a reading".
    const int end = area.x + area.width;
    for (int u = nextNonZero(l, area.x, end); u < end;) {
      const int stop = runEnd(l, u, end, l[u]);
      const auto id = static_cast<std::uint8_t>(id_of_label_[l[u]]);
      if (id != 0) {
        if (id == tracked_id)
          writeRun(d, u, stop, id, map, mask);
        else
          writeRun(d, u, stop, id, map, nullptr);
        if (id == tracked_id) {
          // Room for every pixel of the run (within the reserve), written
          // through a pointer, then cut to the readings: no capacity check
          // per point and no counting pass.
          const std::size_t first = out.points.size();
          out.points.resize(first + static_cast<std::size_t>(stop - u));
          Eigen::Vector3f* point = out.points.data() + first;
          backProjectRun(d, rays_.rx(), ry, u, stop, point);
          out.points.resize(static_cast<std::size_t>(point - out.points.data()));
        }
      }
      u = nextNonZero(l, stop, end);
    }
  }
  out.user_pixels = static_cast<int>(out.points.size());
  // Both are zero outside `area` (n == 0: everywhere).
  written_map_.buffer = out.user_map;
  written_mask_.buffer = out.user_mask;
  written_map_.area = written_mask_.area = n > 0 ? area : cv::Rect();
  if (out.user_id != 0) out.user_box = written_mask_.area;
  // Next frame's ids start from this map: the output's buffer itself, not a
  // copy. The users pass reads it before this segmenter writes a map again
  // (into it, when the caller passes the same output), and nobody else
  // writes into an output buffer.
  previous_map_ = out.user_map;
  previous_user_id_ = out.user_id;
  if (background_.method() == BackgroundMethod::Running) background_.learnRunning(depth, out.user_mask);
}

}  // namespace opensf
