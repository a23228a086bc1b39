#pragma once
// The classificators: which feature track is the head, a hand, a foot or the
// manipulator's end. The manual's rules with their parameters: a label is
// given once a track qualifies and stays until the track is lost (a young
// head's, ClassifierCues::waiting, is chosen again each frame); hands wait
// for the head; left and right are the person's own, split across the body:
// by the side of the plane through the torso, the head and the direction the
// torso faces (facing the camera, the person's left hand is on the image's
// right in an unmirrored camera; side-on, the near hand is the side turned
// toward the camera). Beyond the manual, a hand label gives way when its
// track is clearly wrong for it (across the body with a free hand waiting on
// its side, much nearer the centre than a free track, or down at the feet),
// and a lost hand's label moves on to a hand born since the loss on its side.
//
// The manual's hand and manipulator rules also wait for motion (a summed
// mean speed). By default (fitting.classify_by_motion off) geometry stands in
// for it: a track far enough from the centre along the body, so a person
// standing still is classified within the lifetimes.
#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "core/features/feature_detector.h"
#include "core/features/feature_tracker.h"
#include "core/fitting/fitting_params.h"
#include "core/fitting/skeleton_model.h"
#include "core/fitting/skeleton_result.h"

namespace opensf {

using TrackLabels = std::vector<std::pair<int, FeatureRole>>;  // track id -> role
bool hasRole(const TrackLabels& labels, FeatureRole role);
// The track labelled `role`, nullptr when none is (or its track is gone).
const Track* trackOf(const TrackLabels& labels, const std::vector<Track>& tracks, FeatureRole role);
// The other hand's role (other roles unchanged).
FeatureRole otherHand(FeatureRole role);
// The hand labels exchanged; the verdicts' roles and hand checks exchanged.
void swapHandLabels(TrackLabels& labels);
void swapHandVerdicts(std::vector<TrackVerdict>& verdicts);
// The foot labels exchanged (other roles unchanged); the verdicts' roles
// and foot checks exchanged.
void swapFootLabels(TrackLabels& labels);
void swapFootVerdicts(std::vector<TrackVerdict>& verdicts);
// The person's right across the body (camera frame, not unit): `facing`
// crossed with up, the torso -> head line (without a head, the vertical).
Eigen::Vector3d bodyRight(const FeatureSet& features, const Track* head, const Eigen::Vector3d& facing);

// What the fitter knows beyond the tracks.
struct ClassifierCues {
  // The mean depth of the user's points (metres; NaN: not known). The torso
  // point is the surface under the mask's centroid: side-on that is the near
  // arm, 0.2-0.25 m in front of the head, so the XZ check takes the depth
  // from the body's mean.
  float body_depth = std::numeric_limits<float>::quiet_NaN();
  // No skeleton yet: a head track TrackClassifier::kYoungHeadAge frames old
  // may start one; hands still wait for a head head.min_lifetime old.
  bool waiting = false;
  // The hands passed each other (hand_crossing.h): each hand belongs on the
  // other side.
  bool hands_crossed = false;
  // The fit faces the camera (SkeletonFitter::facingCamera(); so does a
  // skeleton not fitted yet): a protrusion's tip may then be a hand. Turned
  // further, the near shoulder and upper arm stand out in front of the chest
  // (synthetic:turn at 1.70 m: the near hand's label went to one at -50
  // degrees).
  bool facing_camera = true;
  // The fitted shoulders (camera frame; last frame's pose), when the model
  // has them: a track at one is the shoulder's bump, not a hand.
  bool has_shoulders = false;
  std::array<Eigen::Vector3d, 2> shoulders{};
};

class TrackClassifier {
 public:
  struct Params {
    ClassifierParams classifiers;
    bool by_motion = false;
    double min_limb_geodesic = 0.35;  // geometric rule: metres from the centre along the body
  };

  // While no skeleton is fitted, a head track this many frames old may
  // start one (ClassifierCues::waiting): walking in, the head shows about ten
  // frames before it has lived head.min_lifetime frames.
  static constexpr int kYoungHeadAge = 3;

  void setParams(const Params& params) { params_ = params; }
  // Updates `labels` for this frame: drops the labels of tracks gone, gives
  // the model's missing roles to tracks that qualify. `size` scales the
  // geometric distances to the fitted body; `facing` (camera frame, unit) is
  // the direction the torso faces, (0, 0, -1) toward the camera.
  // `verdicts` (optional) gets one entry per track, in the tracks' order:
  // per role, the check that decided, written as the rules run.
  // `cues`: what the fitter knows beyond the tracks.
  void classify(const std::vector<FeatureRole>& roles, const FeatureSet& features,
                const std::vector<Track>& tracks, double size, const Eigen::Vector3d& facing,
                TrackLabels& labels, std::vector<TrackVerdict>* verdicts = nullptr,
                const ClassifierCues& cues = {}) const;
  // Both foot labels are on measured tracks and each clearly across the body,
  // the sides told as classify tells them. No rule of classify frees either
  // then (a label gives way only to a free foot): SkeletonFitter exchanges
  // them where the person faces the camera.
  bool feetAcross(const std::vector<FeatureRole>& roles, const FeatureSet& features,
                  const std::vector<Track>& tracks, double size, const Eigen::Vector3d& facing,
                  const TrackLabels& labels) const;

 private:
  Params params_;
};

}  // namespace opensf
