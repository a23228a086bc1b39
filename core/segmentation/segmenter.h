#pragma once
// SegmentationBackground and its relatives: the user's silhouette out of a
// depth frame. Background subtraction (or, without a background frame, floor,
// far range and depth edges removed), erosion, median, external contours; the
// person-sized components form the user map, whose ids stay stable frame to
// frame by overlap; the tracked user's filled contour is the user mask.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/camera/ray_table.h"
#include "core/segmentation/background_model.h"
#include "core/segmentation/contours.h"
#include "core/segmentation/no_background.h"
#include "core/segmentation/segmentation_params.h"

namespace opensf {

struct UserInfo {
  int id = 0;              // in the user map, 1..255
  int pixels = 0;          // filled contour pixels with a reading
  cv::Rect box;
  cv::Point2f centroid;    // of those pixels
  int contour = -1;        // index into UserSegment::contours
  bool on_floor = false;   // background none: its feet are on the fitted floor
};

struct UserSegment {
  cv::Mat1b foreground;  // after threshold, erosion and median: what the contours are found on
  cv::Mat1b user_map;    // 0 = nobody, else the user's id
  cv::Mat1b user_mask;   // 255 = the tracked user, with a depth reading
  std::vector<std::vector<cv::Point>> contours;  // every external contour found
  std::vector<UserInfo> users;                    // the person-sized ones, largest first
  int user_id = 0;       // the tracked user's id, 0 = nobody
  int user_pixels = 0;
  cv::Point2f centroid{0, 0};       // 2D centroid of the user mask (pixels)
  cv::Rect user_box;                // the user mask is zero outside it (a bound, not the tight box)
  std::vector<Eigen::Vector3f> points;  // the user's point cloud, metres
  FloorPlane floor;
};

struct SegmenterState {
  BackgroundState background;
  cv::Mat1b user_map;  // the previous frame's, for stable ids
  int next_id = 1;
  int user_id = 0;     // the previous frame's tracked user (background none keeps it)
  SegmenterState clone() const;
};

class Segmenter {
 public:
  struct Params {
    BackgroundParams background;
    SegmentationParams segmentation;
  };

  Segmenter() = default;
  explicit Segmenter(const Params& params) { setParams(params); }
  void setParams(const Params& params);
  void reset();

  // depth in mm (0 = no reading); `camera` gives metres for the point cloud,
  // the floor and the person-size check.
  void process(const cv::Mat1w& depth, const CameraIntrinsics& camera, UserSegment& out);

  const cv::Mat1w& background() const { return background_.background(); }
  SegmenterState saveState() const;
  void restoreState(const SegmenterState& state);

 private:
  // Returns the box of the foreground written into fg.
  cv::Rect thresholdAgainstBackground(const cv::Mat1w& depth, const cv::Mat1w& background, cv::Mat1b& fg) const;
  void foregroundWithoutBackground(const cv::Mat1w& depth, UserSegment& out);  // segmenter_without_background.cpp
  // Erosion then median of `fg` inside `roi` (the foreground's box and the
  // filters' reach), in place.
  void erodeAndMedian(cv::Mat1b& fg, cv::Rect roi);
  // Also gives the component's median depth (metres).
  bool personSized(const std::vector<cv::Point>& contour, const cv::Mat1b& foreground, const cv::Mat1w& depth,
                   const CameraIntrinsics& camera, double& median_z);
  void assignIds(int candidates);
  int joinStackedPieces(const UserSegment& out, int n);
  const UserInfo* chooseWithoutBackground(const std::vector<UserInfo>& users) const;
  void attachParts(const UserInfo& user, const UserSegment& out, const cv::Mat1w& depth, const CameraIntrinsics& camera);
  bool partOfUserWithoutBackground(const UserInfo& user, std::uint8_t label, const std::vector<cv::Point>& part,
                                   const UserSegment& out, const cv::Mat1w& depth, const CameraIntrinsics& camera);
  // Hysteresis (segmenter_grow.cpp): the tracked user's label grows into
  // touching pixels at least segmentation.grow_threshold in front of the
  // background. Returns the box of what it added.
  cv::Rect growUser(const UserInfo& user, const UserSegment& out, const cv::Mat1w& depth, const cv::Mat1w& background);
  // How near a shadow-cut part must be to the user's outline to belong to it (pixels).
  static int gapFor(int width);

  // An output image as this segmenter last wrote it: the buffer (held, so a
  // buffer at the same address is that one, not a new one malloc put there)
  // and the box outside of which it is zero. A copy of the segmenter did not
  // write it, so a copy forgets. Like every output buffer it belongs to the
  // segmenter until the next process(): nobody else writes into it.
  struct Written {
    cv::Mat1b buffer;
    cv::Rect area;
    Written() = default;
    Written(const Written&) {}
    Written& operator=(const Written&) {
      buffer.release();
      area = {};
      return *this;
    }
  };
  // Zeroes `image` but for `keep` (which the caller clears): only the
  // written area when it is the written buffer.
  static void clearOutput(cv::Mat1b& image, const Written& written, cv::Rect keep);

  Params params_;
  BackgroundModel background_;
  RayTable rays_;
  cv::Mat1b ring_;                   // erodeAndMedian's rows: horizontal minima, eroded rows
  std::vector<std::uint8_t> row_;    // one input row with a 255 border
  std::vector<std::uint8_t> column_counts_;  // the median's, per column of the window's rows
  ContourTracer tracer_;
  ContourFiller filler_;
  cv::Mat1b labels_;       // candidate index + 1 per filled contour
  cv::Rect labels_dirty_;  // where labels_ may be non-zero
  cv::Mat1b previous_map_;  // the last frame's user map: the buffer of out.user_map it wrote
  Written written_map_, written_mask_;  // out.user_map and out.user_mask: 600 KB a frame less to clear
  cv::Mat kernel_;
  int next_id_ = 1;
  int previous_user_id_ = 0;
  // Per-candidate bookkeeping, fixed size: at most kMaxUsers components.
  static constexpr int kMaxUsers = 32;
  std::array<std::array<int, 256>, kMaxUsers> overlap_{};
  std::array<UserInfo, kMaxUsers> candidates_{};
  std::array<double, kMaxUsers> sum_u_{}, sum_v_{};
  std::array<double, kMaxUsers> median_z_{};  // of each candidate's pixels, metres
  std::array<int, 256> id_of_label_{};
  std::array<int, kMaxUsers> joined_{};  // the candidate a piece split off this frame joined, or -1
  std::vector<std::uint16_t> scratch_;
  std::vector<int> grow_stack_;  // growUser's flood: pixel indices (y * width + x)
  std::array<int, kMaxUsers> attached_{};  // contours attachParts gave the tracked user (the first kMaxUsers)
  int attached_count_ = 0;
  cv::Rect attached_box_;  // the bounding box of those parts (empty: none)
  std::vector<char> is_candidate_;
  FloorFitter floor_fitter_;  // background none
  std::vector<std::int16_t> near3_;  // background none: three rows of 1x3 nearest readings
  PersonTest person_test_;
  struct Piece {  // background none: a component that is no person alone
    int contour = -1;
    PersonShape shape;
  };
  std::array<Piece, kMaxUsers> pieces_{};
  int pieces_count_ = 0;
};

}  // namespace opensf
