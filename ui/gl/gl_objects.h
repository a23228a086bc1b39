#pragma once
// Small owners of GL objects: a 2D texture (a depth image as R16, or RGBA8),
// an offscreen framebuffer that panels render into and ImGui shows as an
// image, and a vertex buffer of vec3 (+ optional vec3 colour) for points and
// lines. Each frees its objects; all need a current GL context.
#include <vector>

#include <glm/vec3.hpp>
#include <opencv2/core.hpp>

#include "ui/gl/gl.h"

namespace opensf::ui {

class Texture2D {
 public:
  Texture2D() = default;
  ~Texture2D();
  Texture2D(const Texture2D&) = delete;
  Texture2D& operator=(const Texture2D&) = delete;

  // 16-bit depth (mm) into a GL_R16 texture: a shader reads mm / 65535.
  void uploadDepth(const cv::Mat1w& depth_mm);
  // 8-bit RGBA, row 0 at the top as ImGui::Image shows it with uv (0,0)-(1,1).
  void uploadRgba(const cv::Mat4b& rgba);
  GLuint id() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void create();
  void upload(const cv::Mat& image, GLint internal_format, GLenum format, GLenum type, int alignment);
  GLuint texture_ = 0;
  int width_ = 0;
  int height_ = 0;
};

class Framebuffer {
 public:
  Framebuffer() = default;
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  // (Re)allocates when the size changes; `with_depth` adds a depth buffer.
  void resize(int width, int height, bool with_depth);
  // Binds it as the render target with its viewport; unbind() restores the window.
  void bind() const;
  static void unbind(int window_width, int window_height);
  GLuint colorTexture() const { return color_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void release();
  GLuint framebuffer_ = 0;
  GLuint color_ = 0;
  GLuint depth_ = 0;
  int width_ = 0;
  int height_ = 0;
};

struct ColoredVertex {
  glm::vec3 position;
  glm::vec3 color;
};

// A vertex array + buffer: attribute 0 = vec3 position, attribute 1 = vec3
// colour (when uploaded with colours).
class VertexBuffer {
 public:
  VertexBuffer() = default;
  ~VertexBuffer();
  VertexBuffer(const VertexBuffer&) = delete;
  VertexBuffer& operator=(const VertexBuffer&) = delete;

  void upload(const float* xyz, int count);  // positions only
  void upload(const std::vector<ColoredVertex>& vertices);
  void draw(GLenum mode) const;
  int count() const { return count_; }

 private:
  void create();
  GLuint vao_ = 0;
  GLuint vbo_ = 0;
  int count_ = 0;
};

}  // namespace opensf::ui
