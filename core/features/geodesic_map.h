#pragma once
// The geodesic distance map: Dijkstra over the user's pixels on a working
// grid, edge weight = 3D distance between the back-projected pixels, edges
// with a depth step above geodesic.max_z_dist removed. Unreached body pixels
// are islands. The predecessor of every pixel is kept, so the geodesic path
// from any feature back to the centre can be walked.
//
// Speed: the buffers live in the output and in the mapper and are reused, so
// a steady stream of frames of one size allocates nothing; the grid has a one
// pixel off-body border so neighbours need no bounds checks.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/camera/ray_table.h"
#include "core/features/feature_params.h"

namespace opensf {

struct GeodesicMap {
  int width = 0;   // working grid (input / step)
  int height = 0;
  int step = 1;    // working pixel (x, y) is input pixel (x * step, y * step)
  // Padded grids ((height + 2) x (width + 2)); index i = (y + 1) * stride + x + 1.
  cv::Mat1f distance_padded;       // metres; < 0 = not on the body or not reached
  cv::Mat1i predecessor_padded;    // padded index of the previous pixel toward the source; -1 = none
  cv::Mat3f points_padded;         // camera-space metres; 0 off the body
  cv::Mat1b islands;               // width x height: 255 = body pixel the source cannot reach over
                                   // gated edges (bridged islands get distances but stay marked)
  cv::Point source{-1, -1};        // working pixel Dijkstra started from; (-1, -1) = no body
  cv::Rect cells;                  // working cells that may be on the body: every other is off it
                                   // (empty: not known, any cell may be)
  float max_distance = 0;
  int body_pixels = 0;
  int reached_pixels = 0;
  int island_pixels = 0;

  int stride() const { return width + 2; }
  int index(int x, int y) const { return (y + 1) * stride() + x + 1; }
  cv::Point pixelOf(int index) const { return {index % stride() - 1, index / stride() - 1}; }
  bool valid() const { return source.x >= 0; }
  float distanceAt(int x, int y) const { return distance_padded.ptr<float>(0)[index(x, y)]; }
  Eigen::Vector3f pointAt(int x, int y) const {
    const cv::Vec3f& p = points_padded.ptr<cv::Vec3f>(0)[index(x, y)];
    return {p[0], p[1], p[2]};
  }
  // The distances on the working grid (a view, no copy).
  cv::Mat1f distance() const;
  // Working pixels from (x, y) back to the source, appended to `path`.
  void pathToSource(int x, int y, std::vector<cv::Point>& path) const;
};

enum class GeodesicQueue {
  BinaryHeap,  // std::push_heap/pop_heap on reserved storage, lazy deletion
  Buckets,     // monotone bucket (Dial) queue, 1 mm buckets, label-correcting: exact
};

class GeodesicMapper {
 public:
  struct Params {
    GeodesicParams geodesic;
    GeodesicQueue queue = GeodesicQueue::Buckets;
  };

  GeodesicMapper() = default;
  explicit GeodesicMapper(const Params& params) : params_(params) {}
  void setParams(const Params& params) { params_ = params; }
  const Params& params() const { return params_; }

  // depth (mm) and the user's mask at input resolution; `centroid` is the
  // mask's 2D centroid (input pixels). Dijkstra starts at the body pixel
  // nearest to it (the centroid itself may be off the body).
  void process(const cv::Mat1w& depth, const cv::Mat1b& user_mask, cv::Point2f centroid,
               const CameraIntrinsics& camera, GeodesicMap& out) {
    process(depth, user_mask, cv::Rect(0, 0, user_mask.cols, user_mask.rows), centroid, camera, out);
  }
  // The same, told that the mask is zero outside `mask_box` (input pixels;
  // UserSegment::user_box): only the grid cells inside it are looked at.
  void process(const cv::Mat1w& depth, const cv::Mat1b& user_mask, cv::Rect mask_box, cv::Point2f centroid,
               const CameraIntrinsics& camera, GeodesicMap& out);

 private:
  void run(GeodesicMap& out);  // from seeds_, whose distances are set
  void bridgeIslands(GeodesicMap& out);
  void runHeap(GeodesicMap& out);
  void runBuckets(GeodesicMap& out);
  template <int N> void runHeap(GeodesicMap& out);     // N neighbours
  template <int N> void runBuckets(GeodesicMap& out);
  int neighbourCount() const { return params_.geodesic.neighbor_precision == 4 ? 4 : 8; }

  Params params_;
  RayTable rays_;
  std::array<int, 8> offsets_{};  // padded-index steps to the neighbours, the 4 cross ones first
  std::vector<std::pair<float, int>> heap_;
  // Bucket queue as FIFO lists in flat arrays (no vector per bucket, so a
  // frame with a fuller bucket than any before allocates nothing).
  std::vector<int> bucket_head_, bucket_tail_;  // entry index per bucket, -1 = empty
  struct BucketEntry {
    int node;
    int next;  // the bucket's next entry, -1 = last
  };
  std::vector<BucketEntry> entries_;
  std::vector<int> queued_in_;  // per node: the bucket holding its unexpanded entry, -1 = none
  std::vector<int> seeds_;
  cv::Rect cells_;  // this frame's cells inside the mask's box: only they can be on the body

  // The output grids as this mapper last wrote them: the buffers (held, so a
  // buffer at the same address is that one, not a new one malloc put there)
  // and the cells outside of which they hold the off-body values (distance
  // -1, predecessor -1, point 0, island 0). A copy of the mapper did not
  // write them, so a copy forgets. Like every output buffer they belong to
  // the mapper until the next process(): nobody else writes into them.
  struct Written {
    cv::Mat distance, predecessor, points, islands;
    cv::Rect cells;
    Written() = default;
    Written(const Written&) {}
    Written& operator=(const Written&) {
      distance.release();
      predecessor.release();
      points.release();
      islands.release();
      cells = {};
      return *this;
    }
    bool wrote(const GeodesicMap& map) const;
  };
  // Sets the cells of `area` but those of `keep` (working grid) off the body
  // in every output grid.
  static void clearCells(GeodesicMap& out, cv::Rect area, cv::Rect keep);
  // Sets the padded grids' one-cell border off the body.
  static void clearBorder(GeodesicMap& out);
  Written written_;
  std::vector<int> component_;
  std::vector<int> island_;
};

}  // namespace opensf
