#include "core/synthetic/depth_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/LU>

namespace opensf {
namespace {

constexpr float kNearestZ = 0.05f;  // primitives reaching nearer are not drawn

}  // namespace

DepthRenderer::DepthRenderer(const CameraIntrinsics& camera, const RoomLayout& room)
    : camera_(camera), room_(room) {
  const float tilt = static_cast<float>(room.camera_tilt * std::numbers::pi / 180.0);
  // World (y up) -> level camera (y down) -> tilted down about the camera's x axis.
  Eigen::Matrix3f level;
  level << 1, 0, 0, 0, -1, 0, 0, 0, 1;
  Eigen::Matrix3f tilt_m;
  tilt_m << 1, 0, 0, 0, std::cos(tilt), -std::sin(tilt), 0, std::sin(tilt), std::cos(tilt);
  world_to_camera_ = tilt_m * level;
  camera_position_ = Eigen::Vector3f(0, static_cast<float>(room.camera_height), 0);
  ray_x_.resize(camera.width);
  ray_y_.resize(camera.height);
  for (int u = 0; u < camera.width; ++u) ray_x_[u] = static_cast<float>((u - camera.cx) / camera.fx);
  for (int v = 0; v < camera.height; ++v) ray_y_[v] = static_cast<float>((v - camera.cy) / camera.fy);
  renderRoom();
  beginFrame();
}

Eigen::Vector3f DepthRenderer::worldToCamera(const Eigen::Vector3f& world) const {
  return world_to_camera_ * (world - camera_position_);
}

void DepthRenderer::renderRoom() {
  room_depth_.create(camera_.height, camera_.width);
  const Eigen::Matrix3d camera_to_world = world_to_camera_.transpose().cast<double>();
  const double h = room_.camera_height;
  for (int v = 0; v < camera_.height; ++v) {
    float* row = room_depth_.ptr<float>(v);
    for (int u = 0; u < camera_.width; ++u) {
      // With the ray's camera z = 1, the ray parameter is the camera depth.
      const Eigen::Vector3d d = camera_to_world * Eigen::Vector3d(ray_x_[u], ray_y_[v], 1.0);
      double t = std::numeric_limits<double>::infinity();
      if (d.y() < 0) t = std::min(t, -h / d.y());
      if (d.z() > 0) t = std::min(t, room_.back_wall_z / d.z());
      if (d.x() > 0) t = std::min(t, room_.side_wall_x / d.x());
      // The cabinet: slab test against its box.
      const Eigen::Vector3d origin(0, h, 0);
      double t_near = 0, t_far = std::numeric_limits<double>::infinity();
      for (int axis = 0; axis < 3 && t_near <= t_far; ++axis) {
        if (std::abs(d[axis]) < 1e-12) {
          if (origin[axis] < room_.cabinet_min[axis] || origin[axis] > room_.cabinet_max[axis]) t_far = -1;
          continue;
        }
        double t0 = (room_.cabinet_min[axis] - origin[axis]) / d[axis];
        double t1 = (room_.cabinet_max[axis] - origin[axis]) / d[axis];
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
      }
      if (t_near <= t_far && t_near > 0) t = std::min(t, t_near);
      row[u] = static_cast<float>(t);
    }
  }
}

void DepthRenderer::beginFrame() {
  room_depth_.copyTo(depth_);
  labels_.create(camera_.height, camera_.width);
  labels_.setTo(kRoomLabel);
}

void DepthRenderer::drawBody(const PosedBody& body, std::uint8_t label) {
  for (const auto& c : body.capsules) drawCapsule(c, label);
  for (const auto& e : body.ellipsoids) drawEllipsoid(e, label);
}

cv::Rect DepthRenderer::projectedBounds(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const {
  if (lo.z() < kNearestZ) return {};
  float u_min = std::numeric_limits<float>::max(), v_min = u_min;
  float u_max = -u_min, v_max = -u_min;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                            (corner & 4) ? hi.z() : lo.z());
    const Eigen::Vector2f px = camera_.project(p);
    u_min = std::min(u_min, px.x());
    u_max = std::max(u_max, px.x());
    v_min = std::min(v_min, px.y());
    v_max = std::max(v_max, px.y());
  }
  const int u0 = std::max(0, static_cast<int>(std::floor(u_min)));
  const int v0 = std::max(0, static_cast<int>(std::floor(v_min)));
  const int u1 = std::min(camera_.width - 1, static_cast<int>(std::ceil(u_max)));
  const int v1 = std::min(camera_.height - 1, static_cast<int>(std::ceil(v_max)));
  if (u1 < u0 || v1 < v0) return {};
  return {u0, v0, u1 - u0 + 1, v1 - v0 + 1};
}

void DepthRenderer::drawCapsule(const Capsule& world_capsule, std::uint8_t label) {
  const Eigen::Vector3f a = worldToCamera(world_capsule.a);
  const Eigen::Vector3f b = worldToCamera(world_capsule.b);
  const float r = world_capsule.radius;
  const cv::Rect box = projectedBounds(a.cwiseMin(b).array() - r, a.cwiseMax(b).array() + r);
  if (box.empty()) return;
  // Ray from the camera centre o = 0 along d = (x, y, 1): the infinite
  // cylinder first, then the end spheres where the hit lies beyond a cap.
  const Eigen::Vector3f ba = b - a;
  const Eigen::Vector3f oa = -a;
  const Eigen::Vector3f ob = -b;
  const float baba = ba.dot(ba);
  const float baoa = ba.dot(oa);
  const float r2 = r * r;
  const float cyl_c = baba * oa.dot(oa) - baoa * baoa - r2 * baba;
  const float oa_c = oa.dot(oa) - r2;
  const float ob_c = ob.dot(ob) - r2;
  auto sphere = [](const Eigen::Vector3f& d, float dd, const Eigen::Vector3f& oc, float c) {
    const float half_b = d.dot(oc);
    const float h = half_b * half_b - dd * c;
    return h < 0 ? std::numeric_limits<float>::infinity() : (-half_b - std::sqrt(h)) / dd;
  };
  for (int v = box.y; v < box.y + box.height; ++v) {
    float* z_row = depth_.ptr<float>(v);
    std::uint8_t* label_row = labels_.ptr<std::uint8_t>(v);
    const float dy = ray_y_[v];
    for (int u = box.x; u < box.x + box.width; ++u) {
      const Eigen::Vector3f d(ray_x_[u], dy, 1.0f);
      const float dd = d.dot(d);
      const float bard = ba.dot(d);
      const float qa = baba * dd - bard * bard;
      const float qb = baba * d.dot(oa) - baoa * bard;
      float t = std::numeric_limits<float>::infinity();
      if (qa > 1e-9f * baba * dd) {
        const float h = qb * qb - qa * cyl_c;
        if (h < 0) continue;  // misses the infinite cylinder, so the capsule too
        t = (-qb - std::sqrt(h)) / qa;
        const float y = baoa + t * bard;
        if (y <= 0) t = sphere(d, dd, oa, oa_c);
        else if (y >= baba) t = sphere(d, dd, ob, ob_c);
      } else {  // looking along the axis: only the end spheres show
        t = std::min(sphere(d, dd, oa, oa_c), sphere(d, dd, ob, ob_c));
      }
      if (t > 0 && t < z_row[u]) {
        z_row[u] = t;
        label_row[u] = label;
      }
    }
  }
}

void DepthRenderer::drawEllipsoid(const Ellipsoid& world_ellipsoid, std::uint8_t label) {
  const Eigen::Vector3f c = worldToCamera(world_ellipsoid.centre);
  const Eigen::Matrix3f axes = world_to_camera_ * world_ellipsoid.axes;
  // Bounding box of the ellipsoid: half-extent along each camera axis is the
  // norm of that row of the axes matrix.
  const Eigen::Vector3f extent = axes.rowwise().norm();
  const cv::Rect box = projectedBounds(c - extent, c + extent);
  if (box.empty()) return;
  // In the ellipsoid's own frame it is the unit sphere: x' = axes^-1 (x - c).
  const Eigen::Matrix3f to_unit = axes.inverse();
  const Eigen::Vector3f o = to_unit * (-c);
  const float oo_c = o.dot(o) - 1.0f;
  for (int v = box.y; v < box.y + box.height; ++v) {
    float* z_row = depth_.ptr<float>(v);
    std::uint8_t* label_row = labels_.ptr<std::uint8_t>(v);
    const Eigen::Vector3f row_part = to_unit.col(1) * ray_y_[v] + to_unit.col(2);
    for (int u = box.x; u < box.x + box.width; ++u) {
      const Eigen::Vector3f d = to_unit.col(0) * ray_x_[u] + row_part;
      const float dd = d.dot(d);
      const float half_b = o.dot(d);
      const float h = half_b * half_b - dd * oo_c;
      if (h < 0) continue;
      const float t = (-half_b - std::sqrt(h)) / dd;
      if (t > 0 && t < z_row[u]) {
        z_row[u] = t;
        label_row[u] = label;
      }
    }
  }
}

}  // namespace opensf
