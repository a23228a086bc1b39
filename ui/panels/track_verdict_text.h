#pragma once
// The classifier's verdicts (SkeletonResult::verdicts) as the Features
// panel's lines: the enum and numbers the classifier wrote, formatted here
// and only here.
#include <string>

#include "core/fitting/skeleton_result.h"

namespace opensf::ui {

// One role's check, e.g. "left_hand: 0.21 m from the centre along the body,
// needs 0.35"; empty for a role the classifier did not look at.
std::string roleCheckText(FeatureRole role, const RoleCheck& check);
// The verdict's summary: its label's reason, else the role it came closest to.
std::string verdictSummary(const TrackVerdict& verdict);

}  // namespace opensf::ui
