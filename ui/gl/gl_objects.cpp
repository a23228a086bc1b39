#include "ui/gl/gl_objects.h"

#include <cstddef>

namespace opensf::ui {

Texture2D::~Texture2D() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

void Texture2D::create() {
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  // Nearest: interpolating between a person and "no reading" (0) would invent
  // depths, and the panels' images are read pixel by pixel.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void Texture2D::upload(const cv::Mat& image, GLint internal_format, GLenum format, GLenum type, int alignment) {
  if (texture_ == 0) create();
  glBindTexture(GL_TEXTURE_2D, texture_);
  const cv::Mat contiguous = image.isContinuous() ? image : image.clone();
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  if (contiguous.cols != width_ || contiguous.rows != height_) {
    width_ = contiguous.cols;
    height_ = contiguous.rows;
    glTexImage2D(GL_TEXTURE_2D, 0, internal_format, width_, height_, 0, format, type, contiguous.data);
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, format, type, contiguous.data);
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

void Texture2D::uploadDepth(const cv::Mat1w& depth_mm) { upload(depth_mm, GL_R16, GL_RED, GL_UNSIGNED_SHORT, 2); }

void Texture2D::uploadRgba(const cv::Mat4b& rgba) { upload(rgba, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, 4); }

Framebuffer::~Framebuffer() { release(); }

void Framebuffer::release() {
  if (depth_ != 0) glDeleteRenderbuffers(1, &depth_);
  if (color_ != 0) glDeleteTextures(1, &color_);
  if (framebuffer_ != 0) glDeleteFramebuffers(1, &framebuffer_);
  depth_ = color_ = framebuffer_ = 0;
  width_ = height_ = 0;
}

void Framebuffer::resize(int width, int height, bool with_depth) {
  if (width == width_ && height == height_ && framebuffer_ != 0) return;
  release();
  width_ = width;
  height_ = height;
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  if (with_depth) {
    glGenRenderbuffers(1, &depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
}

void Framebuffer::unbind(int window_width, int window_height) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, window_width, window_height);
}

VertexBuffer::~VertexBuffer() {
  if (vbo_ != 0) glDeleteBuffers(1, &vbo_);
  if (vao_ != 0) glDeleteVertexArrays(1, &vao_);
}

void VertexBuffer::create() {
  if (vao_ != 0) return;
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
}

void VertexBuffer::upload(const float* xyz, int count) {
  create();
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(count) * 3 * sizeof(float), xyz, GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glDisableVertexAttribArray(1);
  glBindVertexArray(0);
  count_ = count;
}

void VertexBuffer::upload(const std::vector<ColoredVertex>& vertices) {
  create();
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(ColoredVertex)), vertices.data(),
               GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ColoredVertex),
                        reinterpret_cast<const void*>(offsetof(ColoredVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ColoredVertex),
                        reinterpret_cast<const void*>(offsetof(ColoredVertex, color)));
  glBindVertexArray(0);
  count_ = static_cast<int>(vertices.size());
}

void VertexBuffer::draw(GLenum mode) const {
  if (count_ == 0) return;
  glBindVertexArray(vao_);
  glDrawArrays(mode, 0, count_);
  glBindVertexArray(0);
}

}  // namespace opensf::ui
