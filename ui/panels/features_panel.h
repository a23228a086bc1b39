#pragma once
// Feature tracking, drawn from the FrameResult: each live track with its id,
// the label the skeleton gave it ("none" until the fitter classifies it) and
// why (the classifier's verdict; hover a track or its row for every role's
// check), measured (filled) or extrapolated (hollow), its trail over the last
// frames, its velocity, and a table with its lifespan and speeds.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "ui/panel.h"
#include "ui/panels/image_view.h"

namespace opensf::ui {

class FeaturesPanel final : public Panel {
 public:
  FeaturesPanel() : Panel("Features", true) {}

 protected:
  void drawContents(UiContext& ctx) override;

 private:
  struct TrailPoint {
    int id;
    cv::Point2f pixel;
  };
  void remember(const FrameResult& result);
  void drawOverlay(const FrameResult& result) const;
  const Track* hoveredTrack(const FrameResult& result) const;
  void drawTable(const FrameResult& result) const;

  ImageView view_;
  std::shared_ptr<const FrameResult> shown_;
  // Track pixels by frame index: trails follow the frame on show, also when
  // stepping back (the kept frames are the first pass's).
  std::map<std::int64_t, std::vector<TrailPoint>> history_;
  int trail_frames_ = 20;
  float velocity_scale_ = 10;  // frames of motion the arrow shows
  bool show_measured_ = true;
};

}  // namespace opensf::ui
