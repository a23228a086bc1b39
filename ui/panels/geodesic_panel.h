#pragma once
// The geodesic distance map on its working grid, colour-mapped (near the
// centre blue, far red), with the islands the source cannot reach marked,
// the iso-patch boundaries, the Dijkstra source and the feature points
// (the patches' local maxima). Hover shows the geodesic distance.
#include <memory>

#include "ui/panel.h"
#include "ui/panels/image_view.h"

namespace opensf::ui {

class GeodesicPanel final : public Panel {
 public:
  GeodesicPanel() : Panel("Geodesic", true) {}

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  void rebuild(const FrameResult& result);
  void drawOverlay(const FrameResult& result) const;

  ImageView view_;
  std::shared_ptr<const FrameResult> shown_;
  bool show_patches_ = true;
  bool show_islands_ = true;
  bool dirty_ = true;
};

}  // namespace opensf::ui
