#pragma once
// Hands that cross. When the hands meet in front of the body (forearms
// crossing on the chest), one hand hides the other or neither is a geodesic
// extremum, and the tracker's ids cannot follow them through: each id comes
// back on its own side, so the hand labels would come out on the wrong hands
// while the arms stay crossed (synthetic:cross_arms: each hand on the other,
// 26 cm off, for the whole hold). Hands that come together moving toward
// each other pass: when the two labelled hand tracks close in across the
// body from apart, meet, and part again on the sides they came from, the
// labels are exchanged, and the hands are crossed (the classifier's side
// checks for hands turn round) until they pass back or both labels are lost.
#include <vector>

#include <Eigen/Core>

#include "core/features/feature_tracker.h"
#include "core/fitting/track_classifier.h"

namespace opensf {

struct HandCrossingState {
  bool crossed = false;     // the left hand is on the person's right
  bool met = false;         // the hands closed in and are together now
  float side_before = 0;    // the separation's sign before they met (+1, -1)
  int frames_since_apart = 1000;  // since the hands were last apart
};

// One frame: `right` is the person's right across the body (camera frame,
// any length > 0), `torso` the torso point, `size` the fitted size (scales
// the distances), `facing_camera` whether the fit faces the camera (side-on
// the hands swing one behind the other, and across the body is depth, where
// a facing a little off puts them together). Exchanges the hand labels in
// `labels` where the hands passed each other but their tracks did not; true
// when it did.
bool followHandCrossing(HandCrossingState& state, TrackLabels& labels, const std::vector<Track>& tracks,
                        const Eigen::Vector3d& torso, const Eigen::Vector3d& right, double size,
                        bool facing_camera);

}  // namespace opensf
