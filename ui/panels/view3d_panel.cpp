#include "ui/panels/view3d_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include <Eigen/Geometry>
#include <glm/gtc/matrix_transform.hpp>

#include "ui/panels/skeleton_overlay.h"

namespace opensf::ui {
namespace {

// The sensor's frame is OpenCV's (x right, y down, z forward); the view's
// world is OpenGL's (x right, y up, looking down -z), a rotation of it by pi
// about x, so nothing is mirrored.
const glm::mat4 kCameraToWorld = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, -1.0f, -1.0f));

// Without a fitted floor (the segmenter fits one only with background method
// none): a level reference grid 1.2 m below the sensor, in front of it, to
// judge scale and tilt.
constexpr float kGridDrop = 1.2f;

std::vector<ColoredVertex> referenceGrid() {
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

// The segmenter's floor plane as a grid of the reference grid's size, centred
// under the point 3 m in front of the sensor; green-grey to tell it apart.
std::vector<ColoredVertex> fittedGrid(const FloorPlane& floor) {
  const Eigen::Vector3f n = floor.normal.normalized();
  const Eigen::Vector3f ahead(0, 0, 3);
  const Eigen::Vector3f centre = ahead - (n.dot(ahead) + floor.d / floor.normal.norm()) * n;
  const Eigen::Vector3f across = (Eigen::Vector3f::UnitX() - n.x() * n).normalized();
  const Eigen::Vector3f along = n.cross(across).normalized();
  const glm::vec3 color(0.3f, 0.5f, 0.35f);
  const auto at = [&](float a, float b) {
    const Eigen::Vector3f p = centre + a * across + b * along;
    return glm::vec3(p.x(), p.y(), p.z());
  };
  std::vector<ColoredVertex> lines;
  for (int i = -6; i <= 6; ++i) {
    const float t = 0.5f * static_cast<float>(i);
    lines.push_back({at(t, -3.0f), color});
    lines.push_back({at(t, 3.0f), color});
    lines.push_back({at(-3.0f, t), color});
    lines.push_back({at(3.0f, t), color});
  }
  return lines;
}

glm::vec3 toGlm(const Eigen::Vector3d& v) {
  return glm::vec3(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

// The colour of the axis a rotation turns about: x red, y green, z blue.
glm::vec3 axisColor(DofKind kind) {
  switch (kind) {
    case DofKind::RotateX: return {0.95f, 0.35f, 0.35f};
    case DofKind::RotateY: return {0.35f, 0.9f, 0.4f};
    default: return {0.4f, 0.55f, 1.0f};
  }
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
  grid_.upload(referenceGrid());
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
  ImGui::SetNextItemWidth(90);
  const bool from_script = std::exchange(recolor_, false);
  const bool recolor = ImGui::Combo("colour", &color_by_, "by depth\0by user\0") || from_script;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("By user: the segment's user map; the tracked user dark green, other users by id, the rest grey.");
  ImGui::SameLine();
  if (ImGui::Checkbox("limits", &show_limits_) && ctx.result) {
    updateLimits(ctx.result->skeleton);
    dirty_ = true;
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Each joint's allowed range per rotation (the model's limits): an arc swept by the bone it\n"
                      "moves, red about x, green y, blue z; the bone itself is the current angle.");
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
  // A new source: aim at its first frame, as at the start.
  if (ctx.status.source_name != source_name_) {
    source_name_ = ctx.status.source_name;
    aim_at_next_frame_ = true;
  }
  if (aim_at_next_frame_ && ctx.result && ctx.result != shown_) {
    reset_requested_ = true;
    aim_at_next_frame_ = false;
  }
  if (ctx.result && (ctx.result != shown_ || step != pixel_step_ || recolor)) {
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
  ImDrawList* list = ImGui::GetWindowDrawList();
  if (!shown_) list->AddText(ImVec2(origin.x + 8, origin.y + 8), IM_COL32(200, 200, 200, 255), "No frame yet: open a source.");
  // Which floor is drawn.
  char floor_label[128];
  if (fitted_floor_)
    std::snprintf(floor_label, sizeof floor_label, "floor: fitted, %.2f m below, %.0f deg", floor_height_, floor_tilt_);
  else
    std::snprintf(floor_label, sizeof floor_label, "floor: grid 1.2 m below (not fitted)");
  list->AddText(ImVec2(origin.x + 6, origin.y + static_cast<float>(height) - ImGui::GetTextLineHeight() - 4),
                fitted_floor_ ? IM_COL32(140, 220, 160, 255) : IM_COL32(170, 170, 180, 255), floor_label);
  // How the skeleton is fitted: where it faces, its yaw window, size, energy.
  if (ctx.result && ctx.result->skeleton.fitted)
    list->AddText(ImVec2(origin.x + 6, origin.y + 4), IM_COL32(200, 200, 210, 255), fitSummary(ctx.result->skeleton).c_str());
}

std::string View3DPanel::fitSummary(const SkeletonResult& skeleton) {
  const double yaw = skeleton.yaw;
  // Short lines: the default layout's 3D view fits about 39 characters.
  char facing[48];
  if (skeleton.model == "manipulator")  // an arm from a free base: no facing
    std::snprintf(facing, sizeof facing, "a free arm");
  else if (std::abs(yaw) < 10)
    std::snprintf(facing, sizeof facing, "yaw %.0f deg, facing the camera", yaw);
  else if (std::abs(yaw) > 170)
    std::snprintf(facing, sizeof facing, "yaw %.0f deg, back to the camera", yaw);
  else
    std::snprintf(facing, sizeof facing, "yaw %.0f deg", yaw);
  char text[192];
  std::snprintf(text, sizeof text, "%.*s: %s\n%ssize %.2f, energy %.4f, %d iter.",
                static_cast<int>(skeleton.model.size()), skeleton.model.data(), facing,
                skeleton.yaw_window_centre != 0 ? "yaw window turned round\n" : "", skeleton.size, skeleton.energy,
                skeleton.iterations);
  return text;
}

void View3DPanel::updateCloud(const std::shared_ptr<const FrameResult>& result) {
  std::vector<Eigen::Vector3f> points;
  depthToPointCloud(result->depth, result->intrinsics, pixel_step_, points);
  const cv::Mat1b& users = result->segment.user_map;
  if (color_by_ == 1 && users.size() == result->depth.size()) {
    // The same pixels in the same order as depthToPointCloud, with the
    // user map's colour (grey by depth where nobody is).
    std::vector<ColoredVertex> colored;
    colored.reserve(points.size());
    const cv::Vec3b tracked{40, 140, 65};  // the Segmentation overview's green, darker under the joints
    std::size_t i = 0;
    for (int v = 0; v < result->depth.rows; v += pixel_step_) {
      const auto* depth = result->depth.ptr<std::uint16_t>(v);
      const auto* user = users.ptr<std::uint8_t>(v);
      for (int u = 0; u < result->depth.cols; u += pixel_step_) {
        if (depth[u] == 0) continue;
        const Eigen::Vector3f& p = points[i++];
        glm::vec3 color;
        if (user[u] == 0) {
          color = glm::vec3(0.55f - 0.08f * std::clamp(p.z() - 1.0f, 0.0f, 4.0f));
        } else {
          const cv::Vec3b c = user[u] == result->segment.user_id ? tracked : idColor(user[u]);
          color = glm::vec3(c[0], c[1], c[2]) / 255.0f;
        }
        colored.push_back({{p.x(), p.y(), p.z()}, color});
      }
    }
    cloud_.upload(colored);
  } else {
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points upload as packed xyz");
    cloud_.upload(points.empty() ? nullptr : points.front().data(), static_cast<int>(points.size()));
  }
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
  updateLimits(result->skeleton);
  updateFloor(*result);
  shown_ = result;
  dirty_ = true;
}

void View3DPanel::updateFloor(const FrameResult& result) {
  const FloorPlane& floor = result.segment.floor;
  const bool found = floor.found && floor.normal.norm() > 0;
  if (found) {
    const float norm = floor.normal.norm();
    const float height = floor.d / norm;
    const float tilt = std::acos(std::clamp(-floor.normal.y() / norm, -1.0f, 1.0f)) * 180.0f / std::numbers::pi_v<float>;
    if (!fitted_floor_ || height != floor_height_ || tilt != floor_tilt_) grid_.upload(fittedGrid(floor));
    floor_height_ = height;
    floor_tilt_ = tilt;
  } else if (fitted_floor_) {
    grid_.upload(referenceGrid());
  }
  fitted_floor_ = found;
}

// Per rotational dof of each joint: the arc its bone (to the joint's first
// child) sweeps from the dof's min to its max, the other dofs as fitted, at
// 40% of the bone's length, with spokes at both ends.
void View3DPanel::updateLimits(const SkeletonResult& skeleton) {
  std::vector<ColoredVertex> lines;
  if (show_limits_ && skeleton.fitted && !skeleton.pose.empty()) {
    const SkeletonModel& model = skeletonModel(skeleton.model);
    if (!kinematics_ || kinematics_->model().name != model.name) kinematics_ = std::make_unique<SkeletonKinematics>(model);
    const SkeletonKinematics& kin = *kinematics_;
    if (static_cast<int>(skeleton.pose.size()) == kin.size()) {
      const PoseVector pose = Eigen::Map<const Eigen::VectorXd>(skeleton.pose.data(), kin.size());
      PosedJoints posed;
      kin.forward(pose, posed);
      const auto& joints = model.joints;
      for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
        int child = -1;
        for (int c = j + 1; c < static_cast<int>(joints.size()) && child < 0; ++c)
          if (joints[c].parent == j) child = c;
        if (child < 0) continue;
        const Eigen::Vector3d bone_world = posed.position[child] - posed.position[j];
        const double length = bone_world.norm();
        if (length < 1e-6) continue;
        // The reported joint (smoothed) is where the arcs go.
        const SkeletonJoint* shown = skeleton.find(joints[j].name);
        const Eigen::Vector3d centre = shown ? shown->position.cast<double>() : posed.position[j];
        const Eigen::Matrix3d parent = joints[j].parent >= 0 ? posed.frame[joints[j].parent] : Eigen::Matrix3d::Identity();
        const Eigen::Vector3d local = posed.frame[j].transpose() * bone_world / length;  // in the joint's frame
        const auto& dofs = joints[j].dofs;
        for (std::size_t k = 0; k < dofs.size(); ++k) {
          const Dof& d = dofs[k];
          if (d.kind != DofKind::RotateX && d.kind != DofKind::RotateY && d.kind != DofKind::RotateZ) continue;
          // frame = parent * before * R_k(angle) * after
          Eigen::Matrix3d before = Eigen::Matrix3d::Identity(), after = Eigen::Matrix3d::Identity();
          const int first = kin.dofBegin(j);
          for (std::size_t m = 0; m < dofs.size(); ++m) {
            const Eigen::Matrix3d r = SkeletonKinematics::rotation(dofs[m].kind, pose[first + static_cast<int>(m)]);
            if (m < k) before = before * r;
            if (m > k) after = after * r;
          }
          const Eigen::Vector3d tail = after * local;
          const glm::vec3 color = axisColor(d.kind);
          constexpr int kSegments = 24;
          const double radius = 0.4 * length;
          // The root's yaw window turns round while the back is to the camera.
          const double shift = j == 0 && d.kind == DofKind::RotateY ? skeleton.yaw_window_centre : 0.0;
          glm::vec3 previous{};
          for (int s = 0; s <= kSegments; ++s) {
            const double angle = shift + d.min + (d.max - d.min) * s / kSegments;
            const glm::vec3 p = toGlm(centre + radius * (parent * before * SkeletonKinematics::rotation(d.kind, angle) * tail));
            if (s > 0) {
              lines.push_back({previous, color});
              lines.push_back({p, color});
            }
            if (s == 0 || s == kSegments) {
              lines.push_back({toGlm(centre), color * 0.6f});
              lines.push_back({p, color * 0.6f});
            }
            previous = p;
          }
        }
      }
    }
  }
  limits_.upload(lines);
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
  points_program_.set("use_color", color_by_ == 1 ? 1 : 0);
  cloud_.draw(GL_POINTS);
  if (skeleton_.count() > 0) {
    // On top of the cloud: the skeleton sits inside the body's surface.
    glDisable(GL_DEPTH_TEST);
    lines_program_.use();
    lines_program_.set("mvp", mvp);
    skeleton_.draw(GL_LINES);
    if (limits_.count() > 0) limits_.draw(GL_LINES);
  }
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_PROGRAM_POINT_SIZE);
  const ImGuiIO& io = ImGui::GetIO();
  Framebuffer::unbind(static_cast<int>(io.DisplaySize.x * io.DisplayFramebufferScale.x),
                      static_cast<int>(io.DisplaySize.y * io.DisplayFramebufferScale.y));
}

}  // namespace opensf::ui
