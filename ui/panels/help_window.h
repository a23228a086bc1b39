#pragma once
// The keys, and where the rest is explained.
#include "ui/panel.h"

namespace opensf::ui {

class HelpWindow final : public Panel {
 public:
  HelpWindow();

 protected:
  void drawContents(UiContext& ctx) override;
};

}  // namespace opensf::ui
