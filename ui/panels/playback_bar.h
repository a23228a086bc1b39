#pragma once
// Play/pause, steps of 1 and 10, first/last, a seek slider, the frame index
// and time, playback speed and repeat: all as commands to the session.
#include "ui/panel.h"

namespace opensf::ui {

class PlaybackBar final : public Panel {
 public:
  PlaybackBar();

 protected:
  void drawContents(UiContext& ctx) override;
  ImGuiWindowFlags windowFlags() const override {
    return ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoScrollbar;
  }

 private:
  void drawButtons(UiContext& ctx);
  void drawSeekSlider(UiContext& ctx);
  void drawSpeedAndRepeat(UiContext& ctx);

  int seek_drag_ = 0;  // the slider's value while it is held
  bool seek_active_ = false;
};

}  // namespace opensf::ui
