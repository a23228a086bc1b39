#pragma once
// One window of the workbench. Subclasses draw their contents; the base
// places the window (default layout on first use or after "Reset layout")
// and gives it the close button the View menu mirrors.
#include <string>

#include <imgui.h>

#include "ui/layout.h"
#include "ui/ui_context.h"

namespace opensf::ui {

class Panel {
 public:
  Panel(std::string title, bool visible_by_default)
      : title_(std::move(title)), visible_(visible_by_default), visible_by_default_(visible_by_default) {}
  virtual ~Panel() = default;
  Panel(const Panel&) = delete;
  Panel& operator=(const Panel&) = delete;

  const std::string& title() const { return title_; }
  bool& visible() { return visible_; }
  bool visibleByDefault() const { return visible_by_default_; }

  void draw(UiContext& ctx) {
    if (!visible_) return;
    const WindowRect rect = defaultWindowRect(title_, ImGui::GetIO().DisplaySize);
    const ImGuiCond cond = ctx.reset_layout ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
    ImGui::SetNextWindowPos(rect.pos, cond);
    ImGui::SetNextWindowSize(rect.size, cond);
    if (ImGui::Begin(title_.c_str(), &visible_, windowFlags())) drawContents(ctx);
    ImGui::End();
  }

 protected:
  virtual void drawContents(UiContext& ctx) = 0;
  virtual ImGuiWindowFlags windowFlags() const { return 0; }

 private:
  std::string title_;
  bool visible_;
  bool visible_by_default_;
};

}  // namespace opensf::ui
