#include "ui/panels/ground_truth_panel.h"

#include <algorithm>
#include <string>

#include "ui/panels/skeleton_overlay.h"

namespace opensf::ui {

void GroundTruthPanel::drawContents(UiContext& ctx) {
  if (!ctx.result || ctx.result->depth.empty()) {
    ImGui::TextDisabled("No frame yet: open a source (Source window).");
    return;
  }
  const FrameResult& r = *ctx.result;
  if (!r.truth) {
    ImGui::TextDisabled("This source has no ground truth (the synthetic scene and its recordings have).");
    return;
  }
  if (ctx.result != shown_) {
    view_.upload(ctx.images.greyDepthOf(ctx.result));
    shown_ = ctx.result;
  }
  view_.draw(std::min(ImGui::GetContentRegionAvail().y * 0.5f,
                      ImGui::GetTextLineHeightWithSpacing() * (3.0f + r.truth->joints.size())));
  drawOverlay(r);
  drawErrors(r);
}

void GroundTruthPanel::drawOverlay(const FrameResult& r) const {
  ImDrawList* list = view_.beginOverlay();
  drawSkeleton2D(list, r.skeleton, [this](cv::Point2f p) { return view_.toScreen(p); });
  for (const JointTruth& j : r.truth->joints) {
    const ImVec2 at = view_.toScreen(j.pixel.x(), j.pixel.y());
    const ImU32 color = j.visible ? IM_COL32(80, 200, 255, 255) : IM_COL32(80, 200, 255, 110);
    // Ground truth as diamonds, so it never looks like a fitted joint.
    list->AddQuad(ImVec2(at.x, at.y - 5), ImVec2(at.x + 5, at.y), ImVec2(at.x, at.y + 5), ImVec2(at.x - 5, at.y), color,
                  2.0f);
  }
  view_.endOverlay();
}

void GroundTruthPanel::drawErrors(const FrameResult& r) const {
  const bool fitted = r.skeleton.fitted;
  if (!fitted) {
    ImGui::TextDisabled("ground truth: diamonds (faint: occluded); no fitted skeleton yet, so no errors");
  } else {
    double sum = 0;
    int matched = 0;
    for (const JointTruth& j : r.truth->joints)
      if (const SkeletonJoint* fit = r.skeleton.find(j.name)) {
        sum += (fit->position - j.position).norm() * 100.0;
        ++matched;
      }
    ImGui::Text("mean error %.1f cm over %d joints matched by name", matched ? sum / matched : 0.0, matched);
  }
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable("joints", 4, flags, ImGui::GetContentRegionAvail())) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* h : {"joint", "true X, Y, Z m", "fitted state", "error cm"}) ImGui::TableSetupColumn(h);
  ImGui::TableHeadersRow();
  for (const JointTruth& j : r.truth->joints) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    if (j.visible)
      ImGui::TextUnformatted(j.name.c_str());
    else
      ImGui::TextDisabled("%s (occluded)", j.name.c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%.3f, %.3f, %.3f", j.position.x(), j.position.y(), j.position.z());
    const SkeletonJoint* fit = fitted ? r.skeleton.find(j.name) : nullptr;
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(fit ? std::string(jointStateName(fit->state)).c_str() : "-");
    ImGui::TableNextColumn();
    if (fit) {
      ImGui::Text("%.1f", (fit->position - j.position).norm() * 100.0);
    } else {
      ImGui::TextDisabled(fitted ? "not in the model" : "-");
    }
  }
  ImGui::EndTable();
}

}  // namespace opensf::ui
