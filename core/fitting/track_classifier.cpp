#include "core/fitting/track_classifier.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace opensf {
namespace {

const Track* findTrack(const std::vector<Track>& tracks, int id) {
  for (const auto& t : tracks)
    if (t.id == id) return &t;
  return nullptr;
}

bool labelled(const TrackLabels& labels, int id) {
  return std::any_of(labels.begin(), labels.end(), [id](const auto& l) { return l.first == id; });
}

bool hasRole(const TrackLabels& labels, FeatureRole role) {
  return std::any_of(labels.begin(), labels.end(), [role](const auto& l) { return l.second == role; });
}

const Track* trackOf(const TrackLabels& labels, const std::vector<Track>& tracks, FeatureRole role) {
  for (const auto& l : labels)
    if (l.second == role) return findTrack(tracks, l.first);
  return nullptr;
}

constexpr double kGeometricHeadReach = 2.5;
// A hand this far across the body (metres, reference size) is on the wrong side.
constexpr double kClearlyAcross = 0.12;
// A free track this much farther from the centre along the body (metres,
// reference size) is the hand rather than the labelled one.
constexpr double kClearlyFarther = 0.25;

bool isLeft(FeatureRole r) { return r == FeatureRole::LeftHand || r == FeatureRole::LeftFoot; }

}  // namespace

void TrackClassifier::classify(const std::vector<FeatureRole>& roles, const FeatureSet& features,
                               const std::vector<Track>& tracks, double size, const Eigen::Vector3d& facing,
                               TrackLabels& labels) const {
  // A label stays until its track is lost (the tracker drops it).
  std::erase_if(labels, [&](const auto& l) { return findTrack(tracks, l.first) == nullptr; });
  if (!features.has_torso) return;
  const ClassifierParams& c = params_.classifiers;
  const auto wants = [&](FeatureRole r) {
    return std::find(roles.begin(), roles.end(), r) != roles.end() && !hasRole(labels, r);
  };
  const auto free = [&](const Track& t) { return t.state == TrackState::Measured && !labelled(labels, t.id); };
  const double limb_geodesic = params_.min_limb_geodesic * size;

  if (wants(FeatureRole::Head)) {
    // The manual takes the highest track within head_max_xz_distance of the
    // torso. The torso (the mask's centroid) moves toward a raised or reaching
    // arm, so without the motion rule the nearest track in XZ within 2.5 times
    // that distance is taken instead.
    const double xz_limit = params_.by_motion ? c.head_max_xz_distance : kGeometricHeadReach * c.head_max_xz_distance;
    const Track* best = nullptr;
    double best_xz = 0;
    for (const auto& t : tracks) {
      if (!free(t) || t.age < c.head_min_lifetime || t.mean_speed > c.head_max_mean_speed) continue;
      if (t.relative.y() >= 0) continue;  // above the torso
      const double xz = std::hypot(t.relative.x(), t.relative.z());
      if (xz > xz_limit) continue;
      if (!best || (params_.by_motion ? t.relative.y() < best->relative.y() : xz < best_xz)) {
        best = &t;
        best_xz = xz;
      }
    }
    if (best) labels.emplace_back(best->id, FeatureRole::Head);
  }

  // Left and right across the body: the person's right is the facing
  // direction crossed with up (the torso -> head line; without a head role,
  // the lower body, the vertical).
  const Track* head = trackOf(labels, tracks, FeatureRole::Head);
  const bool head_role = std::find(roles.begin(), roles.end(), FeatureRole::Head) != roles.end();
  const Eigen::Vector3d torso = features.torso.cast<double>();
  const Eigen::Vector3d up = head ? (head->position.cast<double>() - torso) : Eigen::Vector3d(0, -1, 0);
  const Eigen::Vector3d right = facing.cross(up);
  const double unit = right.norm();
  // How far a track lies on `role`'s side of the body (metres; negative: across).
  const auto sideOf = [&](FeatureRole role, const Track& t) {
    const double s = unit > 0 ? (t.position.cast<double>() - torso).dot(right) / unit : 0.0;
    return isLeft(role) ? -s : s;
  };
  const auto sideMatches = [&](FeatureRole role, const Track& t) { return sideOf(role, t) > 0; };
  const auto handCandidate = [&](FeatureRole role, const Track& t) {
    return free(t) && t.age >= c.hand_min_lifetime && t.relative.y() <= c.hand_torso_height_tolerance &&
           sideMatches(role, t) &&
           (params_.by_motion ? t.summed_speed >= c.hand_min_summed_rel_mean_speed : t.geodesic >= limb_geodesic);
  };

  // A hand label can sit on the wrong track: given while the hands were
  // crossed (or side-on) it is on the other hand once they part; given to a
  // shoulder's bump while the hand lay against the body, it stays there once
  // the hand hangs free. A label gives way to a free, qualifying track on its
  // side when its own track is clearly across the body, or much nearer the
  // centre along the body. Crossed hands keep theirs: no free hand waits.
  const double across = kClearlyAcross * size;
  const double farther = kClearlyFarther * size;
  for (FeatureRole role : {FeatureRole::LeftHand, FeatureRole::RightHand}) {
    const Track* held = trackOf(labels, tracks, role);
    if (!held || held->state != TrackState::Measured) continue;
    const bool held_across = sideOf(role, *held) < -across;
    const bool better_waits = std::any_of(tracks.begin(), tracks.end(), [&](const Track& t) {
      if (!handCandidate(role, t)) return false;
      return (held_across && sideOf(role, t) > across) || t.geodesic > held->geodesic + farther;
    });
    if (better_waits) std::erase_if(labels, [&](const auto& l) { return l.second == role; });
  }

  for (FeatureRole role : {FeatureRole::LeftHand, FeatureRole::RightHand}) {
    if (!wants(role) || (head_role && !head)) continue;  // hands wait for the head
    const Track* best = nullptr;
    for (const auto& t : tracks)
      if (handCandidate(role, t) && (!best || t.geodesic > best->geodesic)) best = &t;
    if (best) labels.emplace_back(best->id, role);
  }

  for (FeatureRole role : {FeatureRole::LeftFoot, FeatureRole::RightFoot}) {
    if (!wants(role)) continue;
    const Track* best = nullptr;
    for (const auto& t : tracks) {
      if (!free(t) || t.age < c.foot_min_lifetime) continue;
      if (t.relative.y() < c.foot_torso_height_tolerance) continue;  // beneath the torso
      if (!sideMatches(role, t)) continue;
      if (!best || t.relative.y() > best->relative.y()) best = &t;
    }
    if (best) labels.emplace_back(best->id, role);
  }

  if (wants(FeatureRole::Effector)) {
    const Track* best = nullptr;
    for (const auto& t : tracks) {
      if (!free(t) || t.age < c.manipulator_min_lifetime) continue;
      if (t.relative.y() > c.manipulator_torso_height_tolerance) continue;
      if (params_.by_motion) {
        if (t.summed_speed < c.manipulator_min_summed_rel_mean_speed || t.speed < c.manipulator_min_rel_speed) continue;
      } else if (t.geodesic < limb_geodesic) {
        continue;
      }
      if (!best || t.geodesic > best->geodesic) best = &t;
    }
    if (best) labels.emplace_back(best->id, FeatureRole::Effector);
  }
}

}  // namespace opensf
