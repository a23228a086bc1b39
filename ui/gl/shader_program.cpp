#include "ui/gl/shader_program.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

namespace opensf::ui {
namespace {

// Thrown and caught inside this file only: load() turns it into error().
struct ShaderFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string readShaderFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw ShaderFailure("shader file " + file.string() +
                        " is missing (is the shaders folder installed beside the binary? --shaders DIR overrides)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string infoLog(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program)
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  if (is_program)
    glGetProgramInfoLog(object, length, nullptr, log.data());
  else
    glGetShaderInfoLog(object, length, nullptr, log.data());
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

GLuint compile(GLenum stage, const std::filesystem::path& file) {
  const std::string source = readShaderFile(file);
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = infoLog(shader, false);
    glDeleteShader(shader);
    throw ShaderFailure("shader " + file.string() + " does not compile: " + log);
  }
  return shader;
}

}  // namespace

ShaderProgram::~ShaderProgram() {
  if (program_ != 0) glDeleteProgram(program_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : program_(std::exchange(other.program_, 0)), error_(std::move(other.error_)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  if (this != &other) {
    if (program_ != 0) glDeleteProgram(program_);
    program_ = std::exchange(other.program_, 0);
    error_ = std::move(other.error_);
  }
  return *this;
}

ShaderProgram ShaderProgram::load(const std::filesystem::path& dir, const std::string& vertex_file,
                                  const std::string& fragment_file) {
  ShaderProgram result;
  GLuint vertex = 0;
  GLuint fragment = 0;
  try {
    vertex = compile(GL_VERTEX_SHADER, dir / vertex_file);
    fragment = compile(GL_FRAGMENT_SHADER, dir / fragment_file);
    const GLuint program = glCreateProgram();
    glAttachShader(program, vertex);
    glAttachShader(program, fragment);
    glLinkProgram(program);
    GLint ok = GL_FALSE;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      const std::string log = infoLog(program, true);
      glDeleteProgram(program);
      throw ShaderFailure("shaders " + (dir / vertex_file).string() + " + " + fragment_file + " do not link: " + log);
    }
    result.program_ = program;
  } catch (const ShaderFailure& e) {
    result.error_ = e.what();
  }
  if (vertex != 0) glDeleteShader(vertex);
  if (fragment != 0) glDeleteShader(fragment);
  return result;
}

void ShaderProgram::use() const { glUseProgram(program_); }

void ShaderProgram::set(const char* name, float value) const {
  glUniform1f(glGetUniformLocation(program_, name), value);
}

void ShaderProgram::set(const char* name, int value) const {
  glUniform1i(glGetUniformLocation(program_, name), value);
}

void ShaderProgram::set(const char* name, const glm::mat4& value) const {
  glUniformMatrix4fv(glGetUniformLocation(program_, name), 1, GL_FALSE, glm::value_ptr(value));
}

}  // namespace opensf::ui
