#pragma once
// Background method none: what replaces the background frame. The floor is
// the lowest large plane of the point cloud (RANSAC); a component is a person
// when its shape above that floor is one (height, width, depth extent,
// standing on the floor). Buffers are kept from frame to frame, so neither
// allocates in steady state.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/camera/ray_table.h"

namespace opensf {

// A floor plane n.p + d = 0, n pointing to the camera side (background none):
// n.p + d is a point's height above the floor.
struct FloorPlane {
  bool found = false;
  Eigen::Vector3f normal{0, -1, 0};
  float d = 0;
  float height(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
};

class FloorFitter {
 public:
  // The floor of `depth` (mm, 0 = no reading; readings at or beyond max_mm are
  // ignored) with `rays` built for its size; floor.found = false when no plane
  // qualifies. Deterministic: the same frame always gives the same floor.
  void fit(const cv::Mat1w& depth, const RayTable& rays, int max_mm, FloorPlane& floor);

 private:
  // One sample per cell of a coarse grid over the image, so a plane's three
  // points can be drawn near each other (a floor may be a small part of the
  // image: three independent draws would rarely all land on it).
  std::vector<Eigen::Vector3f> grid_;
  std::vector<std::uint8_t> has_reading_;
  std::vector<int> valid_;     // indices of cells with a reading
  std::vector<Eigen::Vector3f> points_;  // their points, packed for the inlier counts
};

// A component's shape in metres, measured on a sample of its own pixels.
struct PersonShape {
  float top = 0;          // height above the floor of its highest part (98th percentile)
  float bottom = 0;       // of its lowest part (2nd percentile)
  float width = 0;        // box width at its median depth
  float depth_extent = 0; // 5th to 95th percentile of z
  float median_depth = 0; // z
  bool cut_at_bottom = false;  // touches the image's bottom row: its feet may be out of view
};

class PersonTest {
 public:
  // Nobody reaches higher above the floor (metres): also the bound for a
  // part attached to a user.
  static constexpr float kMaxTop = 2.3f;
  // The shape of the pixels of `labels` equal to `label` inside `box`.
  PersonShape measure(const cv::Mat1b& labels, std::uint8_t label, cv::Rect box, const cv::Mat1w& depth,
                      const RayTable& rays, const CameraIntrinsics& camera, const FloorPlane& floor);
  // Standing or sitting person-sized: top 0.9..2.3 m above the floor, at most
  // 2.2 m wide and 1.3 m deep, lowest part within 0.3 m of the floor unless
  // its feet are out of view.
  static bool isPerson(const PersonShape& shape);
  // Its feet are in view, on the floor.
  static bool onFloor(const PersonShape& shape);
  // Legs on the floor too short to be a person and, at most `gap` pixels above
  // them and overlapping them in columns, an upper body at about their depth
  // that together have a person's height and width.
  static bool isPersonInTwoPieces(const PersonShape& legs, cv::Rect legs_box, const PersonShape& upper,
                                  cv::Rect upper_box, int gap);

 private:
  std::vector<float> heights_, depths_;
};

}  // namespace opensf
