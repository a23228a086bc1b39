#pragma once
// The fitted skeleton drawn over a 2D view of the frame: bones joint ->
// parent, joints coloured by state (tracked green, inferred yellow, not
// tracked red). Nothing is drawn until the fitter engaged (skeleton.fitted).
#include <functional>

#include <imgui.h>
#include <opencv2/core.hpp>

#include "core/fitting/skeleton_result.h"

namespace opensf::ui {

cv::Vec3b jointStateColor(JointState state);
// `to_screen` maps an input image pixel to the screen.
void drawSkeleton2D(ImDrawList* list, const SkeletonResult& skeleton,
                    const std::function<ImVec2(cv::Point2f)>& to_screen);

}  // namespace opensf::ui
