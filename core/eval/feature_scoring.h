#pragma once
// Scores the feature points (issue 5) against a synthetic source's
// extremities (GroundTruth::extremities: head top, hand tips, toes), where a
// geodesic extremum should lie. Per extremity, over the frames where it is
// visible: the share with a feature point within 10 cm (the nearest one;
// one feature may serve two extremities that touch), and which track ids
// served it (the track measured on that nearest feature). The id should stay
// one through a clip except across occlusions: a run is a stretch of
// consecutive visible frames, an id change is a served frame whose id differs
// from the last served frame's in the same run.
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera/frame.h"
#include "core/features/feature_detector.h"
#include "core/features/feature_tracker.h"

namespace opensf {

struct ExtremityScore {
  static constexpr float kRadius = 0.10f;  // metres: "a feature within 10 cm"

  std::string name;
  int visible = 0;       // frames where it is visible
  int within = 0;        // of those, a feature point within kRadius
  int runs = 0;          // stretches of consecutive visible frames
  int distinct_ids = 0;  // track ids that served it
  int id_changes = 0;    // within a run
  std::vector<float> nearest;          // metres to the nearest feature, per visible frame with any feature
  std::vector<std::int64_t> missed;    // visible frames without a feature within kRadius
  double withinRate() const { return visible ? double(within) / visible : 0; }
  double medianNearest() const;
};

struct FeatureEvalSummary {
  std::vector<ExtremityScore> extremities;  // in GroundTruth::extremities' order
  ExtremityScore overall;                   // pooled (missed frames not kept)
  int frames = 0;
};

class FeatureScorer {
 public:
  // Adds one frame; `tracks` are this frame's (Track::feature indexes `features`).
  void add(std::int64_t frame_index, const FeatureSet& features, const std::vector<Track>& tracks,
           const GroundTruth& truth);
  FeatureEvalSummary summary() const;

 private:
  struct Extremity {
    ExtremityScore score;
    bool visible_last_frame = false;
    int last_id = -1;       // last served id in the current run
    std::vector<int> ids;   // every id that served
  };
  Extremity& extremity(const std::string& name);
  std::vector<Extremity> extremities_;
  int frames_ = 0;
};

}  // namespace opensf
