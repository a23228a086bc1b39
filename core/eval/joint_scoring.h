#pragma once
// Scores tracked joints against a source's ground truth, frame by frame.
// A joint counts where its ground truth is visible: detected when the
// tracker reports it tracked or inferred; its 3D error is measured on
// detected frames; "within 5/10 cm" counts over every visible frame (a
// missed joint is not within anything). A left/right swap is a frame where
// a detected left (right) joint lies nearer the other side's truth.
#include <string>
#include <string_view>
#include <vector>

#include "core/camera/frame.h"
#include "core/fitting/skeleton_result.h"

namespace opensf {

struct JointScore {
  std::string name;
  int visible = 0;   // frames with visible ground truth
  int detected = 0;  // of those, tracked or inferred
  int within_5cm = 0;
  int within_10cm = 0;
  int swaps = 0;
  std::vector<float> errors;  // metres, one per detected frame
  double meanError() const;
  double medianError() const;
  double detectionRate() const { return visible ? double(detected) / visible : 0; }
  double within5() const { return visible ? double(within_5cm) / visible : 0; }
  double within10() const { return visible ? double(within_10cm) / visible : 0; }
};

struct EvalSummary {
  std::vector<JointScore> joints;  // the model's joints that have ground truth
  JointScore overall;              // every joint and frame pooled
  int frames = 0;
  int frames_with_person = 0;      // frames with any visible ground-truth joint
  int first_full_skeleton = -1;    // frame index of the first frame where every visible
                                   // end effector is tracked; -1 never
};

class JointScorer {
 public:
  // Adds one frame. Joints of the skeleton without a ground-truth joint of
  // the same name are not scored.
  void add(std::int64_t frame_index, const SkeletonResult& skeleton, const GroundTruth& truth);
  EvalSummary summary() const;

 private:
  JointScore& score(std::string_view name);
  std::vector<JointScore> scores_;
  int frames_ = 0;
  int frames_with_person_ = 0;
  std::int64_t first_full_ = -1;
};

}  // namespace opensf
