#include "ui/panels/timing_panel.h"

#include <algorithm>
#include <cstdio>

namespace opensf::ui {
namespace {

struct StageField {
  const char* name;
  double StageTimes::*field;
};

constexpr StageField kStages[] = {
    {"segmentation", &StageTimes::segmentation_ms}, {"geodesic", &StageTimes::geodesic_ms},
    {"features", &StageTimes::features_ms},         {"tracking", &StageTimes::tracking_ms},
    {"fitting", &StageTimes::fitting_ms},           {"total", &StageTimes::total_ms},
};

}  // namespace

TimingPanel::TimingPanel() : Panel("Timing", true) {}

void TimingPanel::drawContents(UiContext& ctx) {
  const double ui_fps = ctx.ui_frame_ms > 0 ? 1000.0 / ctx.ui_frame_ms : 0.0;
  ImGui::Text("tracking: %.1f fps", ctx.status.tracking_fps);
  ImGui::Text("UI: %.2f ms/frame (%.0f fps)", ctx.ui_frame_ms, ui_fps);
  const TimingHistory history = ctx.session.timings();
  ImGui::TextDisabled("ms per stage, last %zu of %zu frames", history.samples().size(), history.capacity());
  const float width = ImGui::GetContentRegionAvail().x;
  const float height = std::max(28.0f, (ImGui::GetContentRegionAvail().y - 20.0f) / 6.0f - 6.0f);
  for (const StageField& stage : kStages) {
    values_.clear();
    float peak = 0.0f;
    for (const TimingSample& sample : history.samples()) {
      values_.push_back(static_cast<float>(sample.times.*stage.field));
      peak = std::max(peak, values_.back());
    }
    const float last = values_.empty() ? 0.0f : values_.back();
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "%s  %.3f ms (max %.3f)", stage.name, last, peak);
    ImGui::PlotLines(("##" + std::string(stage.name)).c_str(), values_.data(), static_cast<int>(values_.size()), 0,
                     overlay, 0.0f, std::max(peak * 1.1f, 0.01f), ImVec2(width, height));
  }
}

}  // namespace opensf::ui
