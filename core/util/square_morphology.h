#pragma once
// Grey dilation and erosion of a float grid by a square window, as
// cv::dilate/cv::erode with a MORPH_RECT kernel of 2*half+1 and
// BORDER_CONSTANT, but on buffers kept from call to call: no heap
// allocation once the grid's size has been seen and the buffers reserved for
// the largest window (they grow with the window; OpenCV allocates its
// buffers on every call). Separable, rows then columns; each line is a van
// Herk/Gil-Werman running max (min), three comparisons per cell whatever the
// window.
#include <vector>

#include <opencv2/core.hpp>

namespace opensf {

class SquareMorphology {
 public:
  // Per cell: the largest (smallest) value within `half` cells in x and y,
  // cells past the grid's edges being `border` (a view's edges too, where
  // OpenCV would read the parent's cells without BORDER_ISOLATED). `out` may
  // be `in`.
  void dilate(const cv::Mat1f& in, cv::Mat1f& out, int half, float border);
  void erode(const cv::Mat1f& in, cv::Mat1f& out, int half, float border);
  // Room for grids up to `width` x `height` and windows up to `max_half`: a
  // window wider than any before then allocates nothing either.
  void reserve(int width, int height, int max_half);

 private:
  template <class Pick>
  void apply(const cv::Mat1f& in, cv::Mat1f& out, int half, float border, Pick pick);

  cv::Mat1f along_x_;                // the pass along x
  std::vector<float> line_;          // one row padded with `border`, then its suffix extremes
  std::vector<float> line_prefix_;   // its prefix extremes
  std::vector<float> border_row_;    // a row of `border`, above and below the grid
  // The padded rows' prefix and suffix extremes along y, row after row
  // (vectors: their height follows the window, and they only ever grow).
  std::vector<float> prefix_, suffix_;
};

}  // namespace opensf
