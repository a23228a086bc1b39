#pragma once
// The current depth frame as a point cloud (coloured by depth or by user),
// with the camera frustum and the floor (the segmenter's fitted plane when it
// has one, else a level reference grid; the view says which), rendered into
// an offscreen framebuffer and shown inside the window. Left drag orbits,
// right/middle drag pans, the wheel zooms; "Reset view" (key F) looks at the
// cloud from beside the camera. The fitted skeleton (when there is one) is
// drawn in the cloud: bones, joints as crosses coloured by state and, on
// request, each joint's allowed range per rotation (arcs from the model's
// limits, swept by the bone it moves), and, top left, how it is fitted:
// where it faces, whether its yaw window is turned round, its size and
// energy.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/fitting/skeleton_model.h"
#include "ui/gl/gl_objects.h"
#include "ui/gl/shader_program.h"
#include "ui/panel.h"

namespace opensf::ui {

struct OrbitCamera {
  glm::vec3 target{0.0f, 0.0f, 2.5f};  // camera coordinates of the depth sensor, metres
  float yaw = 0.6f;                     // radians around the vertical axis
  float pitch = 0.35f;                  // radians above the horizontal
  float distance = 3.0f;                // metres from target

  glm::mat4 view() const;
};

class View3DPanel final : public Panel {
 public:
  View3DPanel();
  // Aims at the current cloud (or the default view when there is none).
  void resetView() { reset_requested_ = true; }
  // The controls' values, for scripts: 0 by depth / 1 by user; limits on or off.
  void setColorByUser(bool by_user) { color_by_ = by_user ? 1 : 0; recolor_ = true; }
  void setShowLimits(bool show) { show_limits_ = show; recolor_ = true; }

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  void loadShaders(UiContext& ctx);
  void updateCloud(const std::shared_ptr<const FrameResult>& result);
  void updateFrustum(const CameraIntrinsics& camera);
  void updateSkeleton(const SkeletonResult& skeleton);
  void updateLimits(const SkeletonResult& skeleton);
  void updateFloor(const FrameResult& result);
  void handleMouse(ImVec2 size);
  void render(int width, int height);
  void fitView();
  static std::string fitSummary(const SkeletonResult& skeleton);

  bool shaders_loaded_ = false;
  ShaderProgram points_program_;
  ShaderProgram lines_program_;
  Framebuffer target_;
  VertexBuffer cloud_;
  VertexBuffer grid_;
  VertexBuffer frustum_;
  VertexBuffer skeleton_;  // bones and joint crosses, empty until the skeleton is fitted
  VertexBuffer limits_;    // the joint-angle ranges, when asked for
  std::unique_ptr<SkeletonKinematics> kinematics_;  // of the model the limits were drawn for
  std::shared_ptr<const FrameResult> shown_;
  std::string source_name_;        // the source the view was last aimed for
  bool aim_at_next_frame_ = false;
  glm::vec3 cloud_centre_{0.0f, 0.0f, 2.5f};
  float cloud_radius_ = 1.0f;
  float near_m_ = 0.5f;  // colour range: the cloud's own depth range, like the depth view's "Fit range"
  float far_m_ = 4.0f;
  OrbitCamera camera_;
  bool reset_requested_ = false;
  bool dirty_ = true;  // the framebuffer is out of date
  int pixel_step_ = 2;  // every n-th depth pixel in each direction, from the view's width
  float point_size_ = 2.0f;
  int color_by_ = 0;    // 0: depth, 1: user (the segment's user map)
  bool show_limits_ = false;
  bool recolor_ = false;  // an option changed: rebuild the cloud and the limits
  bool fitted_floor_ = false;  // grid_ is the segmenter's floor plane, not the reference grid
  float floor_height_ = 0;     // the fitted floor's distance below the sensor, metres
  float floor_tilt_ = 0;       // its normal's angle from the camera's vertical, degrees
};

}  // namespace opensf::ui
