#include "ui/panels/skeleton_overlay.h"

namespace opensf::ui {

cv::Vec3b jointStateColor(JointState state) {
  switch (state) {
    case JointState::Tracked: return {70, 230, 90};
    case JointState::Inferred: return {250, 210, 40};
    case JointState::NotTracked: break;
  }
  return {240, 60, 50};
}

void drawSkeleton2D(ImDrawList* list, const SkeletonResult& skeleton,
                    const std::function<ImVec2(cv::Point2f)>& to_screen) {
  if (!skeleton.fitted) return;
  const auto color = [](JointState s, int alpha) {
    const cv::Vec3b c = jointStateColor(s);
    return IM_COL32(c[0], c[1], c[2], alpha);
  };
  for (const SkeletonJoint& j : skeleton.joints) {
    if (j.parent < 0 || j.parent >= static_cast<int>(skeleton.joints.size())) continue;
    const SkeletonJoint& parent = skeleton.joints[static_cast<std::size_t>(j.parent)];
    // A bone is as sure as its less sure end.
    const JointState state = static_cast<int>(j.state) < static_cast<int>(parent.state) ? j.state : parent.state;
    list->AddLine(to_screen(parent.pixel), to_screen(j.pixel), color(state, 220), 3.0f);
  }
  for (const SkeletonJoint& j : skeleton.joints) {
    const ImVec2 at = to_screen(j.pixel);
    list->AddCircleFilled(at, 4.5f, color(j.state, 255));
    list->AddCircle(at, 5.0f, IM_COL32(0, 0, 0, 255), 0, 1.0f);
  }
}

}  // namespace opensf::ui
