#include "core/util/square_morphology.h"

#include <algorithm>

namespace opensf {
namespace {

// Each pass is van Herk/Gil-Werman: on the line padded with `half` border
// cells each side and cut into blocks of k = 2*half+1, the window starting
// at padded cell i spans the end of one block and the start of the next, so
// it is pick(suffix within its block from i, prefix within the next up to
// i+k-1): three picks per cell whatever the window.

// Along each row (x), `p` and `prefix` holding the padded row.
template <class Pick>
void pickAlongRow(const float* in, int n, float* out, int half, float border, Pick pick, float* p, float* prefix) {
  const int k = 2 * half + 1, len = n + 2 * half;
  std::fill_n(p, half, border);
  std::copy_n(in, n, p + half);
  std::fill_n(p + half + n, half, border);
  for (int start = 0; start < len; start += k) {
    const int end = std::min(start + k, len);
    prefix[start] = p[start];
    for (int j = start + 1; j < end; ++j) prefix[j] = pick(prefix[j - 1], p[j]);
    for (int j = end - 2; j >= start; --j) p[j] = pick(p[j], p[j + 1]);  // p becomes the suffixes
  }
  for (int i = 0; i < n; ++i) out[i] = pick(p[i], prefix[i + k - 1]);
}

template <class Pick>
void pickRows(const float* a, const float* b, float* out, int n, Pick pick) {
  for (int i = 0; i < n; ++i) out[i] = pick(a[i], b[i]);
}

}  // namespace

void SquareMorphology::reserve(int width, int height, int max_half) {
  const auto line = static_cast<std::size_t>(width + 2 * max_half);
  line_.reserve(line);
  line_prefix_.reserve(line);
  border_row_.reserve(static_cast<std::size_t>(width));
  prefix_.reserve(static_cast<std::size_t>(height + 2 * max_half) * static_cast<std::size_t>(width));
  suffix_.reserve(prefix_.capacity());
}

void SquareMorphology::dilate(const cv::Mat1f& in, cv::Mat1f& out, int half, float border) {
  apply(in, out, half, border, [](float a, float b) { return std::max(a, b); });
}

void SquareMorphology::erode(const cv::Mat1f& in, cv::Mat1f& out, int half, float border) {
  apply(in, out, half, border, [](float a, float b) { return std::min(a, b); });
}

template <class Pick>
void SquareMorphology::apply(const cv::Mat1f& in, cv::Mat1f& out, int half, float border, Pick pick) {
  CV_Assert(half >= 0);
  const int h = in.rows, w = in.cols, k = 2 * half + 1, len = h + 2 * half;
  // Along x, one row at a time.
  along_x_.create(h, w);
  line_.resize(static_cast<std::size_t>(w + 2 * half));
  line_prefix_.resize(line_.size());
  for (int y = 0; y < h; ++y)
    pickAlongRow(in.ptr<float>(y), w, along_x_.ptr<float>(y), half, border, pick, line_.data(), line_prefix_.data());
  // Along y, whole rows at a time (contiguous, so the compiler vectorises).
  border_row_.assign(static_cast<std::size_t>(w), border);
  const auto padded = [&](int r) -> const float* {
    return r >= half && r < h + half ? along_x_.ptr<float>(r - half) : border_row_.data();
  };
  prefix_.resize(static_cast<std::size_t>(len) * static_cast<std::size_t>(w));
  suffix_.resize(prefix_.size());
  const auto prefix = [&](int r) { return prefix_.data() + static_cast<std::ptrdiff_t>(r) * w; };
  const auto suffix = [&](int r) { return suffix_.data() + static_cast<std::ptrdiff_t>(r) * w; };
  for (int start = 0; start < len; start += k) {
    const int end = std::min(start + k, len);
    std::copy_n(padded(start), w, prefix(start));
    for (int r = start + 1; r < end; ++r) pickRows(prefix(r - 1), padded(r), prefix(r), w, pick);
    std::copy_n(padded(end - 1), w, suffix(end - 1));
    for (int r = end - 2; r >= start; --r) pickRows(padded(r), suffix(r + 1), suffix(r), w, pick);
  }
  out.create(h, w);
  for (int y = 0; y < h; ++y) pickRows(suffix(y), prefix(y + k - 1), out.ptr<float>(y), w, pick);
}

}  // namespace opensf
