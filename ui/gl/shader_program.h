#pragma once
// A GLSL program built from two files of the shaders directory at run time.
// Loading never throws: a missing or broken file leaves the program invalid
// with an error naming the file, which the panel shows in the window.
#include <filesystem>
#include <string>

#include <glm/mat4x4.hpp>

#include "ui/gl/gl.h"

namespace opensf::ui {

class ShaderProgram {
 public:
  ShaderProgram() = default;
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept;
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  static ShaderProgram load(const std::filesystem::path& dir, const std::string& vertex_file,
                            const std::string& fragment_file);

  bool valid() const { return program_ != 0; }
  const std::string& error() const { return error_; }
  void use() const;
  void set(const char* name, float value) const;
  void set(const char* name, int value) const;
  void set(const char* name, const glm::mat4& value) const;

 private:
  GLuint program_ = 0;
  std::string error_;
};

}  // namespace opensf::ui
