#pragma once
// Ground truth, when the source has it (the synthetic scene, recordings of
// it): the true joints drawn over the frame beside the fitted ones, and each
// joint's error against the fitted joint of the same name once the skeleton
// is fitted.
#include <memory>

#include "ui/panel.h"
#include "ui/panels/image_view.h"

namespace opensf::ui {

class GroundTruthPanel final : public Panel {
 public:
  GroundTruthPanel() : Panel("Ground truth", true) {}

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  void drawOverlay(const FrameResult& result) const;
  void drawErrors(const FrameResult& result) const;

  ImageView view_;
  std::shared_ptr<const FrameResult> shown_;
};

}  // namespace opensf::ui
