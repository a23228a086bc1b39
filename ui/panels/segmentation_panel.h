#pragma once
// Segmentation, drawn from the FrameResult: the background model's image,
// the foreground after the threshold and after erosion + median, the user
// map with ids, the contours, the tracked user's mask. Hovering a pixel says
// why it is in or out of the user.
#include <memory>

#include "ui/panel.h"
#include "ui/panels/image_view.h"

namespace opensf::ui {

class SegmentationPanel final : public Panel {
 public:
  SegmentationPanel() : Panel("Segmentation", true) {}

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  enum class Layer { Overview, Background, Threshold, UserMap };
  void rebuild(const std::shared_ptr<const FrameResult>& result, FrameImages& images);
  void drawOverlay(const FrameResult& result) const;
  void explainPixel(const FrameResult& result, cv::Point p) const;

  ImageView view_;
  std::shared_ptr<const FrameResult> shown_;
  Layer layer_ = Layer::Overview;
  bool show_contours_ = true;
  bool dirty_ = true;
  double threshold_m_ = 0;  // the value the threshold layer and the hover text use
};

}  // namespace opensf::ui
