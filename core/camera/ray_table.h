#pragma once
// Per-pixel back-projection factors of a camera, computed once per camera and
// size: X = rx(u) * z, Y = ry(v) * z. The stages back-project every user pixel
// every frame; a table lookup and two multiplies beat two divisions.
#include <vector>

#include "core/camera/intrinsics.h"

namespace opensf {

class RayTable {
 public:
  // Factors for pixel u * step (columns) and v * step (rows) of `camera`, a
  // grid of width x height cells; rebuilt only when something changed.
  void build(const CameraIntrinsics& camera, int width, int height, int step = 1) {
    if (camera == camera_ && width == width_ && height == height_ && step == step_) return;
    camera_ = camera;
    width_ = width;
    height_ = height;
    step_ = step;
    rx_.resize(static_cast<std::size_t>(width));
    ry_.resize(static_cast<std::size_t>(height));
    for (int u = 0; u < width; ++u) rx_[static_cast<std::size_t>(u)] = static_cast<float>((u * step - camera.cx) / camera.fx);
    for (int v = 0; v < height; ++v) ry_[static_cast<std::size_t>(v)] = static_cast<float>((v * step - camera.cy) / camera.fy);
  }
  float rx(int u) const { return rx_[static_cast<std::size_t>(u)]; }
  float ry(int v) const { return ry_[static_cast<std::size_t>(v)]; }
  const float* rx() const { return rx_.data(); }  // rx(u) for every u, contiguous (for SIMD)

 private:
  CameraIntrinsics camera_{0, 0, 0, 0, 0, 0};
  int width_ = -1;
  int height_ = -1;
  int step_ = 0;
  std::vector<float> rx_;
  std::vector<float> ry_;
};

}  // namespace opensf
