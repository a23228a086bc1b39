#pragma once
// Per-stage processing time over the last few hundred frames, the tracking
// rate and the UI's own frame time.
#include <vector>

#include "ui/panel.h"

namespace opensf::ui {

class TimingPanel final : public Panel {
 public:
  TimingPanel();

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  std::vector<float> values_;  // reused per plot
};

}  // namespace opensf::ui
