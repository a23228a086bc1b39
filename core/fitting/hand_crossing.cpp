#include "core/fitting/hand_crossing.h"

#include <cmath>

namespace opensf {
namespace {

// Across the body (metres, reference size): hands this far apart are apart,
// this near are together, and part again beyond kParted.
constexpr double kApart = 0.2;
constexpr double kTogether = 0.12;
constexpr double kParted = 0.15;
// Hands that were apart at most this many frames before they met closed in
// (moving toward each other); hands drifting together slowly are not taken
// to pass.
constexpr int kClosingFrames = 10;
// Both hands at least this far in front of the torso point (metres,
// reference size) where they meet: crossed arms lie on the chest.
constexpr double kInFront = 0.05;

}  // namespace

bool followHandCrossing(HandCrossingState& state, TrackLabels& labels, const std::vector<Track>& tracks,
                        const Eigen::Vector3d& torso, const Eigen::Vector3d& right, double size,
                        bool facing_camera) {
  const Track* left = trackOf(labels, tracks, FeatureRole::LeftHand);
  const Track* rightHand = trackOf(labels, tracks, FeatureRole::RightHand);
  if (!left && !rightHand) {
    state = {};  // hands labelled afresh go by their sides
    return false;
  }
  const double unit = right.norm();
  if (!left || !rightHand || unit <= 0) {  // one hand: nothing to follow
    state.met = false;
    state.frames_since_apart = 1000;
    return false;
  }
  // How far the left label's track lies to the person's left of the right
  // label's: about +0.4 m with the arms at the sides.
  const double separation = (rightHand->position - left->position).cast<double>().dot(right) / unit;
  const double gap = std::abs(separation);
  const float side = separation >= 0 ? 1.0f : -1.0f;
  if (!state.met) {
    if (gap >= kApart * size) {
      state.frames_since_apart = 0;
      state.side_before = side;
      return false;
    }
    ++state.frames_since_apart;
    const double front = torso.z() - kInFront * size;
    if (facing_camera && gap < kTogether * size && state.frames_since_apart <= kClosingFrames &&
        left->position.z() < front && rightHand->position.z() < front)
      state.met = true;
    return false;
  }
  if (gap <= kParted * size) return false;  // still together
  state.met = false;
  // Parted, not apart: another meeting needs the hands apart first (hands
  // held about kParted apart would otherwise meet and part every frame).
  state.frames_since_apart = kClosingFrames + 1;
  state.crossed = !state.crossed;  // they passed each other
  const bool bounced = side == state.side_before;  // ... but the tracks came back on their own sides
  if (bounced) {
    swapHandLabels(labels);
  }
  state.side_before = -state.side_before;  // the labels' side now
  return bounced;
}

}  // namespace opensf
