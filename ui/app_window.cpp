#include "ui/app_window.h"

#include <cstdio>
#include <cstdlib>

#include "ui/gl/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "core/util/error.h"

namespace opensf::ui {
namespace {

void reportGlfwError(int code, const char* description) {
  std::fprintf(stderr, "opensf-workbench: GLFW error %d: %s\n", code, description);
}

}  // namespace

std::filesystem::path userConfigDir() {
  std::filesystem::path base;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg != '\0')
    base = xdg;
  else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    base = std::filesystem::path(home) / ".config";
  else
    return {};
  std::error_code ec;
  std::filesystem::create_directories(base / "opensf", ec);
  return ec ? std::filesystem::path() : base / "opensf";
}

AppWindow::AppWindow(int width, int height, const std::string& title, const std::filesystem::path& ini_file,
                     KeyHandler on_key, bool vsync)
    : ini_file_(ini_file.string()), on_key_(std::move(on_key)) {
  glfwSetErrorCallback(reportGlfwError);
  if (glfwInit() != GLFW_TRUE)
    throw Error("cannot start the window system (no display? set DISPLAY, or run under xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    glfwTerminate();
    throw Error("cannot open a " + std::to_string(width) + "x" + std::to_string(height) +
                " window with an OpenGL 3.3 core context");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(vsync ? 1 : 0);
  glfwSetWindowUserPointer(window_, this);
  // Before ImGui's backend installs its callbacks, so it chains to this one.
  glfwSetKeyCallback(window_, &AppWindow::keyCallback);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = ini_file_.empty() ? nullptr : ini_file_.c_str();
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

AppWindow::~AppWindow() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();  // writes the .ini
  glfwDestroyWindow(window_);
#ifndef __SANITIZE_ADDRESS__
  glfwTerminate();
#else
  // glfwTerminate() closes the X display, and with it Mesa unloads its
  // driver; LeakSanitizer then sees the driver's blocks with stacks into an
  // unmapped module, which no suppression can name. Keeping it loaded in
  // sanitizer builds lets tests/lsan.supp name Mesa instead.
#endif
}

void AppWindow::keyCallback(GLFWwindow* window, int key, int, int action, int mods) {
  auto* self = static_cast<AppWindow*>(glfwGetWindowUserPointer(window));
  const bool repeatable = key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT;
  if (action == GLFW_PRESS || (action == GLFW_REPEAT && repeatable)) self->on_key_(key, mods);
}

bool AppWindow::shouldClose() const { return glfwWindowShouldClose(window_) != 0; }

void AppWindow::beginFrame() {
  glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void AppWindow::render() {
  ImGui::Render();
  glViewport(0, 0, framebufferWidth(), framebufferHeight());
  glClearColor(0.06f, 0.06f, 0.07f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void AppWindow::swap() { glfwSwapBuffers(window_); }

int AppWindow::framebufferWidth() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int AppWindow::framebufferHeight() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

}  // namespace opensf::ui
