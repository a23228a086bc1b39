#pragma once
// The GLFW window with an OpenGL 3.3 core context and Dear ImGui on it.
#include <filesystem>
#include <functional>
#include <string>

struct GLFWwindow;

namespace opensf::ui {

// Where the workbench keeps its layout: $XDG_CONFIG_HOME/opensf, else
// ~/.config/opensf (created when missing). Empty when neither can be made.
std::filesystem::path userConfigDir();

class AppWindow {
 public:
  using KeyHandler = std::function<void(int key, int mods)>;

  // Throws opensf::Error when there is no display or no OpenGL 3.3 context.
  // `ini_file` empty: the layout is not persisted.
  AppWindow(int width, int height, const std::string& title, const std::filesystem::path& ini_file,
            KeyHandler on_key, bool vsync);
  ~AppWindow();
  AppWindow(const AppWindow&) = delete;
  AppWindow& operator=(const AppWindow&) = delete;

  bool shouldClose() const;
  void beginFrame();  // events, then ImGui::NewFrame()
  void render();      // ImGui into the default framebuffer
  void swap();
  int framebufferWidth() const;
  int framebufferHeight() const;

 private:
  static void keyCallback(GLFWwindow* window, int key, int scancode, int action, int mods);
  GLFWwindow* window_ = nullptr;
  std::string ini_file_;  // ImGui keeps a pointer to it
  KeyHandler on_key_;
};

}  // namespace opensf::ui
