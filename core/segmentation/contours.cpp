#include "core/segmentation/contours.h"

#include <algorithm>
#include <cstring>

namespace opensf {
namespace {

// The work image's values. OpenCV marks a followed border pixel 2, or -126
// (negative) when the border leaves it eastwards ("right bound"); whether the
// last mark met on a row is positive decides if a component lies inside
// another one. Same marks here, without the sign.
constexpr std::uint8_t kOff = 0;
constexpr std::uint8_t kOn = 1;          // a component pixel not on a followed border
constexpr std::uint8_t kBorder = 2;      // OpenCV's 2
constexpr std::uint8_t kRightBorder = 3; // OpenCV's -126

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the row scan reads words little-endian");

bool isMark(std::uint8_t v) { return v >= kBorder; }
bool isPositive(std::uint8_t v) { return v == kOn || v == kBorder; }  // > 0 as OpenCV's signed char

// The eight neighbours counter-clockwise (image y down) from east, OpenCV's chain code order.
const cv::Point kStep[8] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};

}  // namespace

void ContourTracer::follow(int i0, cv::Point origin, std::vector<cv::Point>& points) {
  std::uint8_t* img = work_.ptr<std::uint8_t>(0);
  const int st = stride_;
  const int delta[8] = {1, -st + 1, -st, -st - 1, -1, st - 1, st, st + 1};
  // An outer border: look clockwise from west for the first neighbour.
  int s = 4, i1 = i0;
  do {
    s = (s - 1) & 7;
    i1 = i0 + delta[s];
  } while (img[i1] == kOff && s != 4);
  if (s == 4) {  // a lone pixel
    img[i0] = kRightBorder;
    points.push_back(origin);
    return;
  }
  int i3 = i0;
  cv::Point pt = origin;
  for (;;) {
    // Counter-clockwise from the direction we came from to the next border pixel.
    const int s_end = s;
    int i4 = i3;
    do {
      ++s;
      i4 = i3 + delta[s & 7];
    } while (img[i4] == kOff);
    s &= 7;
    // Passing east (direction 0) means the east neighbour is off: a right bound.
    if (static_cast<unsigned>(s - 1) < static_cast<unsigned>(s_end))
      img[i3] = kRightBorder;
    else if (img[i3] == kOn)
      img[i3] = kBorder;
    points.push_back(pt);
    pt += kStep[s];
    if (i4 == i0 && i3 == i1) break;  // back at the start, about to repeat the first step
    i3 = i4;
    s = (s + 4) & 7;
  }
}

void ContourTracer::trace(const cv::Mat1b& image, cv::Point offset, std::vector<std::vector<cv::Point>>& contours) {
  const int w = image.cols + 2, h = image.rows + 2;
  // One buffer as large as the largest image yet, so a moving region of
  // interest does not reallocate it.
  if (work_.rows < h || work_.cols < w) work_.create(std::max(h, work_.rows), std::max(w, work_.cols));
  stride_ = static_cast<int>(work_.step1());
  std::uint8_t* base = work_.ptr<std::uint8_t>(0);
  std::fill_n(base, w, kOff);
  std::fill_n(base + static_cast<std::size_t>(h - 1) * static_cast<std::size_t>(stride_), w, kOff);
  for (int y = 1; y < h - 1; ++y) {
    std::uint8_t* row = base + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_);
    const std::uint8_t* in = image.ptr<std::uint8_t>(y - 1);
    row[0] = row[w - 1] = kOff;
    for (int x = 0; x < w - 2; ++x) row[x + 1] = in[x] != 0 ? kOn : kOff;
  }

  points_.clear();
  starts_.clear();
  for (int y = 1; y < h - 1; ++y) {
    const std::uint8_t* row = base + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride_);
    std::uint8_t prev = kOff;
    int last_mark = 0;  // the column of the last border mark met on this row (column 0 is off)
    for (int x = 1;; ++x) {
      // Only where the value changes is there something to do: runs of one
      // value are skipped eight pixels at a time.
      // (The first differing byte from the lowest set bit: little-endian.)
      const std::uint64_t same = 0x0101010101010101ull * prev;
      bool found = false;
      for (; x + 8 <= w - 1; x += 8) {
        std::uint64_t eight;
        std::memcpy(&eight, row + x, sizeof eight);
        if (eight != same) {
          x += __builtin_ctzll(eight ^ same) / 8;
          found = true;
          break;
        }
      }
      if (!found)
        while (x < w - 1 && row[x] == prev) ++x;
      if (x >= w - 1) break;
      const std::uint8_t p = row[x];
      if (prev == kOff && p == kOn) {
        // An outer border starts here, unless the last mark says we are
        // inside a component already followed (in its hole).
        if (!isPositive(row[last_mark])) {
          starts_.push_back(static_cast<int>(points_.size()));
          follow(y * stride_ + x, {x - 1 + offset.x, y - 1 + offset.y}, points_);
          prev = row[x];  // now marked; the last mark stays where it was
          continue;
        }
      } else if (p == kOff && (prev == kOn || prev == kBorder)) {
        // A hole's border starts here: not followed (external contours only).
        if (isMark(prev)) last_mark = x - 1;
      }
      prev = p;
      if (isMark(p)) last_mark = x;
    }
  }
  // Into the output, the last found first as OpenCV lists them. Slot k
  // keeps its vector (surplus ones wait in spare_ and come back in the same
  // order), so its capacity is the longest contour it ever held: replaying
  // frames allocates nothing.
  const std::size_t count = starts_.size();
  while (contours.size() > count) {
    spare_.push_back(std::move(contours.back()));
    contours.pop_back();
  }
  while (contours.size() < count) {
    if (spare_.empty()) {
      contours.emplace_back();
      spare_.reserve(contours.size());  // room to park every vector there is: never grows later
    } else {
      contours.push_back(std::move(spare_.back()));
      spare_.pop_back();
    }
  }
  starts_.push_back(static_cast<int>(points_.size()));
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t found = count - 1 - k;
    contours[k].assign(points_.begin() + starts_[found], points_.begin() + starts_[found + 1]);
  }
}

void ContourFiller::fill(cv::Mat1b& image, const std::vector<cv::Point>& contour, std::uint8_t value) {
  const int n = static_cast<int>(contour.size());
  if (n == 0) return;
  // cv::fillPoly first draws every edge as an 8-connected line: between
  // 8-neighbours, that is the contour's own pixels.
  int y0 = contour[0].y, y1 = contour[0].y;
  for (const cv::Point& p : contour) {
    image(p.y, p.x) = value;
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  // Then its scanline fill: an edge between rows y and y + 1 crosses row y at
  // its upper end, and each row is filled between pairs of crossings in x
  // order (even-odd), both ends included.
  const int rows = y1 - y0 + 1;
  row_start_.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (int i = 0; i < n; ++i) {
    const cv::Point a = contour[static_cast<std::size_t>(i)], b = contour[static_cast<std::size_t>((i + 1) % n)];
    if (a.y != b.y) ++row_start_[static_cast<std::size_t>(std::min(a.y, b.y) - y0 + 1)];
  }
  for (int r = 0; r < rows; ++r) row_start_[static_cast<std::size_t>(r) + 1] += row_start_[static_cast<std::size_t>(r)];
  crossings_.resize(static_cast<std::size_t>(row_start_[static_cast<std::size_t>(rows)]));
  // Place each crossing, counting row_start_ up as a cursor (then it holds the row ends).
  for (int i = 0; i < n; ++i) {
    const cv::Point a = contour[static_cast<std::size_t>(i)], b = contour[static_cast<std::size_t>((i + 1) % n)];
    if (a.y == b.y) continue;
    const cv::Point& top = a.y < b.y ? a : b;
    crossings_[static_cast<std::size_t>(row_start_[static_cast<std::size_t>(top.y - y0)]++)] = top.x;
  }
  int begin = 0;
  for (int r = 0; r < rows; ++r) {
    const int end = row_start_[static_cast<std::size_t>(r)];
    int* xs = crossings_.data() + begin;
    std::sort(xs, xs + (end - begin));
    std::uint8_t* row = image.ptr<std::uint8_t>(y0 + r);
    for (int k = 0; k + 1 < end - begin; k += 2) std::fill(row + xs[k], row + xs[k + 1] + 1, value);
    begin = end;
  }
}

}  // namespace opensf
