#include "ui/panels/view3d_panel.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "ui/panels/skeleton_overlay.h"

namespace opensf::ui {
namespace {

// The sensor's frame is OpenCV's (x right, y down, z forward); the view's
// world is OpenGL's (x right, y up, looking down -z), a rotation of it by pi
// about x, so nothing is mirrored.
const glm::mat4 kCameraToWorld = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, -1.0f, -1.0f));

// Not a fitted floor (that needs the tracking stages): a level reference
// grid 1.2 m below the sensor, in front of it, to judge scale and tilt.
constexpr float kGridDrop = 1.2f;

std::vector<ColoredVertex> floorGrid() {
  std::vector<ColoredVertex> lines;
  const glm::vec3 color(0.35f, 0.35f, 0.38f);
  for (int i = -6; i <= 6; ++i) {
    const float x = 0.5f * static_cast<float>(i);
    lines.push_back({{x, kGridDrop, 0.0f}, color});
    lines.push_back({{x, kGridDrop, 6.0f}, color});
  }
  for (int i = 0; i <= 12; ++i) {
    const float z = 0.5f * static_cast<float>(i);
    lines.push_back({{-3.0f, kGridDrop, z}, color});
    lines.push_back({{3.0f, kGridDrop, z}, color});
  }
  return lines;
}

}  // namespace

glm::mat4 OrbitCamera::view() const {
  const glm::vec3 centre = glm::vec3(kCameraToWorld * glm::vec4(target, 1.0f));
  // yaw = pitch = 0 puts the eye behind the sensor, looking where it looks.
  const glm::vec3 offset(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  return glm::lookAt(centre + distance * offset, centre, glm::vec3(0, 1, 0));
}

View3DPanel::View3DPanel() : Panel("3D View", true) {}

void View3DPanel::loadShaders(UiContext& ctx) {
  shaders_loaded_ = true;
  points_program_ = ShaderProgram::load(ctx.shader_dir, "point.vert", "point.frag");
  lines_program_ = ShaderProgram::load(ctx.shader_dir, "line.vert", "line.frag");
  if (!points_program_.valid()) ctx.status_line.show(points_program_.error(), true);
  if (!lines_program_.valid()) ctx.status_line.show(lines_program_.error(), true);
  grid_.upload(floorGrid());
}

void View3DPanel::drawContents(UiContext& ctx) {
  if (!shaders_loaded_) loadShaders(ctx);
  if (!points_program_.valid() || !lines_program_.valid()) {
    ImGui::TextColored({1, 0.4f, 0.4f, 1}, "3D view unavailable:");
    ImGui::TextWrapped("%s", (points_program_.valid() ? lines_program_ : points_program_).error().c_str());
    return;
  }
  if (ImGui::SmallButton("Reset view")) resetView();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90);
  if (ImGui::SliderFloat("point size", &point_size_, 1.0f, 6.0f, "%.0f px")) dirty_ = true;
  ImGui::SameLine();
  ImGui::TextDisabled("drag: orbit | right drag: pan | wheel: zoom");

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const int width = std::max(16, static_cast<int>(avail.x));
  const int height = std::max(16, static_cast<int>(avail.y));
  // Decimated to what the view can show: about one point per 1.6 screen
  // pixels across the frame's width. A software renderer pays per point (77k
  // points at step 2 took 10-20 ms a frame under llvmpipe in the default
  // layout; step 4 there).
  const int step = ctx.result ? std::clamp(static_cast<int>(std::ceil(ctx.result->depth.cols / (0.6 * width))), 1, 8)
                              : pixel_step_;
  if (ctx.result && (ctx.result != shown_ || step != pixel_step_)) {
    pixel_step_ = step;
    updateCloud(ctx.result);
  }
  if (reset_requested_) fitView();

  // Software GL makes every redraw count: only when something changed.
  if (dirty_ || width != target_.width() || height != target_.height()) render(width, height);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##view", ImVec2(static_cast<float>(width), static_cast<float>(height)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  handleMouse(ImVec2(static_cast<float>(width), static_cast<float>(height)));
  ImGui::GetWindowDrawList()->AddImage(toImTexture(target_.colorTexture()), origin,
                                       ImVec2(origin.x + static_cast<float>(width), origin.y + static_cast<float>(height)),
                                       ImVec2(0, 1), ImVec2(1, 0));
  if (!shown_) ImGui::GetWindowDrawList()->AddText(ImVec2(origin.x + 8, origin.y + 8), IM_COL32(200, 200, 200, 255),
                                                   "No frame yet: open a source.");
}

void View3DPanel::updateCloud(const std::shared_ptr<const FrameResult>& result) {
  std::vector<Eigen::Vector3f> points;
  depthToPointCloud(result->depth, result->intrinsics, pixel_step_, points);
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points upload as packed xyz");
  cloud_.upload(points.empty() ? nullptr : points.front().data(), static_cast<int>(points.size()));
  if (!points.empty()) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (const auto& p : points) sum += p;
    const Eigen::Vector3f mean = sum / static_cast<float>(points.size());
    float radius = 0.0f;
    for (const auto& p : points) radius = std::max(radius, (p - mean).norm());
    cloud_centre_ = glm::vec3(mean.x(), mean.y(), mean.z());
    const auto [near_it, far_it] = std::minmax_element(
        points.begin(), points.end(), [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
    near_m_ = near_it->z();
    far_m_ = std::max(far_it->z(), near_m_ + 0.01f);
    cloud_radius_ = std::clamp(radius, 0.3f, 5.0f);
  }
  if (!shown_ || shown_->intrinsics != result->intrinsics) {
    updateFrustum(result->intrinsics);
    if (!shown_) reset_requested_ = true;  // first frame: aim at it
  }
  updateSkeleton(result->skeleton);
  shown_ = result;
  dirty_ = true;
}

void View3DPanel::updateSkeleton(const SkeletonResult& skeleton) {
  std::vector<ColoredVertex> lines;
  if (skeleton.fitted) {
    const auto at = [](const SkeletonJoint& j) { return glm::vec3(j.position.x(), j.position.y(), j.position.z()); };
    const auto color = [](JointState s) {
      const cv::Vec3b c = jointStateColor(s);
      return glm::vec3(c[0], c[1], c[2]) / 255.0f;
    };
    for (const SkeletonJoint& j : skeleton.joints) {
      if (j.parent >= 0 && j.parent < static_cast<int>(skeleton.joints.size())) {
        const SkeletonJoint& parent = skeleton.joints[static_cast<std::size_t>(j.parent)];
        const JointState state = static_cast<int>(j.state) < static_cast<int>(parent.state) ? j.state : parent.state;
        lines.push_back({at(parent), color(state)});
        lines.push_back({at(j), color(state)});
      }
      constexpr float r = 0.03f;  // a 6 cm cross per joint
      for (int axis = 0; axis < 3; ++axis) {
        glm::vec3 d(0.0f);
        d[axis] = r;
        lines.push_back({at(j) - d, color(j.state)});
        lines.push_back({at(j) + d, color(j.state)});
      }
    }
  }
  skeleton_.upload(lines);
}

void View3DPanel::updateFrustum(const CameraIntrinsics& camera) {
  const float depth = 0.6f;  // a small pyramid: where the sensor is and where it looks
  const glm::vec3 color(0.95f, 0.85f, 0.3f);
  const auto corner = [&](float u, float v) {
    const Eigen::Vector3f p = camera.backProject(u, v, depth);
    return glm::vec3(p.x(), p.y(), p.z());
  };
  const float w = static_cast<float>(camera.width) - 0.5f;
  const float h = static_cast<float>(camera.height) - 0.5f;
  const glm::vec3 c[4] = {corner(-0.5f, -0.5f), corner(w, -0.5f), corner(w, h), corner(-0.5f, h)};
  std::vector<ColoredVertex> lines;
  for (int i = 0; i < 4; ++i) {
    lines.push_back({glm::vec3(0.0f), color});
    lines.push_back({c[i], color});
    lines.push_back({c[i], color});
    lines.push_back({c[(i + 1) % 4], color});
  }
  lines.push_back({glm::vec3(0.0f), {1, 0.2f, 0.2f}});  // x axis, red
  lines.push_back({{0.2f, 0.0f, 0.0f}, {1, 0.2f, 0.2f}});
  frustum_.upload(lines);
}

void View3DPanel::fitView() {
  reset_requested_ = false;
  dirty_ = true;
  camera_ = OrbitCamera{};
  if (shown_) {
    camera_.target = cloud_centre_;
    camera_.distance = std::max(1.2f, cloud_radius_ * 2.6f);
  }
}

void View3DPanel::handleMouse(ImVec2 size) {
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive() && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
    dirty_ = true;
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      camera_.yaw += io.MouseDelta.x * 0.01f;
      camera_.pitch = std::clamp(camera_.pitch + io.MouseDelta.y * 0.01f, -1.5f, 1.5f);
    } else {
      // Pan in the view plane, scaled so the point under the mouse follows it.
      const glm::mat4 view = camera_.view();
      const glm::vec3 right(view[0][0], view[1][0], view[2][0]);
      const glm::vec3 up(view[0][1], view[1][1], view[2][1]);
      const float scale = camera_.distance / std::max(size.y, 1.0f);
      const glm::vec3 move_world = -right * io.MouseDelta.x * scale + up * io.MouseDelta.y * scale;
      camera_.target += glm::vec3(move_world.x, -move_world.y, -move_world.z);  // back to sensor coordinates
    }
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) dirty_ = true;
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f)
    camera_.distance = std::clamp(camera_.distance * std::pow(0.9f, io.MouseWheel), 0.2f, 50.0f);
}

void View3DPanel::render(int width, int height) {
  dirty_ = false;  // redrawn only when the cloud, the camera or the size changes
  target_.resize(width, height, true);
  target_.bind();
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_PROGRAM_POINT_SIZE);
  const glm::mat4 projection =
      glm::perspective(glm::radians(50.0f), static_cast<float>(width) / static_cast<float>(height), 0.05f, 100.0f);
  const glm::mat4 mvp = projection * camera_.view() * kCameraToWorld;
  lines_program_.use();
  lines_program_.set("mvp", mvp);
  grid_.draw(GL_LINES);
  frustum_.draw(GL_LINES);
  points_program_.use();
  points_program_.set("mvp", mvp);
  points_program_.set("near_m", near_m_);
  points_program_.set("far_m", far_m_);
  points_program_.set("point_size", point_size_);
  cloud_.draw(GL_POINTS);
  if (skeleton_.count() > 0) {
    // On top of the cloud: the skeleton sits inside the body's surface.
    glDisable(GL_DEPTH_TEST);
    lines_program_.use();
    lines_program_.set("mvp", mvp);
    skeleton_.draw(GL_LINES);
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_PROGRAM_POINT_SIZE);
  const ImGuiIO& io = ImGui::GetIO();
  Framebuffer::unbind(static_cast<int>(io.DisplaySize.x * io.DisplayFramebufferScale.x),
                      static_cast<int>(io.DisplaySize.y * io.DisplayFramebufferScale.y));
}

}  // namespace opensf::ui
