#include "core/fitting/track_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace opensf {

namespace {

const Track* findTrack(const std::vector<Track>& tracks, int id) {
  for (const auto& t : tracks)
    if (t.id == id) return &t;
  return nullptr;
}

// `role` with `left` and `right` exchanged (other roles unchanged).
FeatureRole exchanged(FeatureRole role, FeatureRole left, FeatureRole right) {
  return role == left ? right : role == right ? left : role;
}

void exchangeLabels(TrackLabels& labels, FeatureRole left, FeatureRole right) {
  for (auto& label : labels) label.second = exchanged(label.second, left, right);
}

void exchangeVerdicts(std::vector<TrackVerdict>& verdicts, FeatureRole left, FeatureRole right) {
  for (TrackVerdict& v : verdicts) {
    v.role = exchanged(v.role, left, right);
    std::swap(v.checks[static_cast<std::size_t>(left)], v.checks[static_cast<std::size_t>(right)]);
  }
}

}  // namespace

bool hasRole(const TrackLabels& labels, FeatureRole role) {
  return std::any_of(labels.begin(), labels.end(), [role](const auto& l) { return l.second == role; });
}

const Track* trackOf(const TrackLabels& labels, const std::vector<Track>& tracks, FeatureRole role) {
  for (const auto& l : labels)
    if (l.second == role) return findTrack(tracks, l.first);
  return nullptr;
}

FeatureRole otherHand(FeatureRole role) { return exchanged(role, FeatureRole::LeftHand, FeatureRole::RightHand); }

void swapHandLabels(TrackLabels& labels) { exchangeLabels(labels, FeatureRole::LeftHand, FeatureRole::RightHand); }

void swapHandVerdicts(std::vector<TrackVerdict>& verdicts) {
  exchangeVerdicts(verdicts, FeatureRole::LeftHand, FeatureRole::RightHand);
}

void swapFootLabels(TrackLabels& labels) { exchangeLabels(labels, FeatureRole::LeftFoot, FeatureRole::RightFoot); }

void swapFootVerdicts(std::vector<TrackVerdict>& verdicts) {
  exchangeVerdicts(verdicts, FeatureRole::LeftFoot, FeatureRole::RightFoot);
}

Eigen::Vector3d bodyRight(const FeatureSet& features, const Track* head, const Eigen::Vector3d& facing) {
  const Eigen::Vector3d up =
      head ? (head->position.cast<double>() - features.torso.cast<double>()) : Eigen::Vector3d(0, -1, 0);
  return facing.cross(up);
}

namespace {

// How far `t` lies toward the person's right of the torso (metres).
double towardRight(const Track& t, const FeatureSet& features, const Eigen::Vector3d& right) {
  const double unit = right.norm();
  return unit > 0 ? (t.position.cast<double>() - features.torso.cast<double>()).dot(right) / unit : 0.0;
}

bool labelled(const TrackLabels& labels, int id) {
  return std::any_of(labels.begin(), labels.end(), [id](const auto& l) { return l.first == id; });
}

constexpr double kGeometricHeadReach = 2.5;
// The head lies at least this far above the torso (metres, reference size)
// when classified by geometry.
constexpr double kHeadMinHeight = 0.3;
// A free track this much higher (metres, reference size) is the head rather
// than the labelled one.
constexpr double kClearlyHigher = 0.15;
// A hand this far across the body (metres, reference size) is on the wrong side.
constexpr double kClearlyAcross = 0.12;
// A free track this much farther from the centre along the body (metres,
// reference size) is the hand rather than the labelled one.
constexpr double kClearlyFarther = 0.25;
// A hand label's track this far below the hands' height limit (metres,
// reference size) is on a foot.
constexpr double kClearlyBelow = 0.2;
// A hand track this near either fitted shoulder (metres, reference size) is
// the shoulder's bump: a hand is a forearm or more from its own shoulder
// unless the elbow folds it there. A hand laid on the other shoulder (arms
// folded high, a hug) is refused too; no clip has that pose, so its cost is
// not measured.
constexpr double kAtShoulder = 0.13;
// A lost hand's label moves on only to a hand reaching about as far along
// the body: at most this much nearer the centre (metres, reference size).
// A hand that jumped keeps its arm's length; an elbow is a forearm nearer.
constexpr double kAboutAsFar = 0.12;
// A foot this far across the body (metres, reference size) is on the wrong
// side: feet stand nearer the midline than hands hang.
constexpr double kFootClearlyAcross = 0.06;

bool isLeft(FeatureRole r) { return r == FeatureRole::LeftHand || r == FeatureRole::LeftFoot; }

// Writes down, per track and role, the check that decided (the verdicts),
// as the rules below run; without a verdict vector it only answers.
class Verdicts {
 public:
  Verdicts(std::vector<TrackVerdict>* out, const std::vector<Track>& tracks) : out_(out), tracks_(tracks) {
    if (!out_) return;
    out_->resize(tracks.size());  // reuses the vector's storage frame to frame
    for (std::size_t i = 0; i < tracks.size(); ++i) (*out_)[i] = {.track_id = tracks[i].id};
  }
  void set(const Track& t, FeatureRole role, VerdictReason reason, double value = 0, double limit = 0,
           int other = -1) {
    if (out_) at(t, role) = {reason, VerdictRanking::None, static_cast<float>(value), static_cast<float>(limit), other};
  }
  // Records `reason` when `failed`; returns `failed`.
  bool fails(const Track& t, FeatureRole role, bool failed, VerdictReason reason, double value = 0, double limit = 0) {
    if (failed) set(t, role, reason, value, limit);
    return failed;
  }
  void setAll(FeatureRole role, VerdictReason reason, int other = -1, double value = 0, double limit = 0) {
    for (const auto& t : tracks_) set(t, role, reason, value, limit, other);
  }
  // A lost hand's label moved on to `t` from track `from` (value: its
  // geodesic, limit: the least it needed).
  void tookLostLabel(const Track& t, FeatureRole role, double value, double limit, int from) {
    if (out_) at(t, role) = {VerdictReason::Chosen, VerdictRanking::TookLostLabel, static_cast<float>(value),
                             static_cast<float>(limit), from};
  }
  // A track that passed every check, with the quantity it is ranked by.
  void qualified(const Track& t, FeatureRole role, VerdictRanking ranking, double value, double limit) {
    if (out_) at(t, role) = {VerdictReason::Outranked, ranking, static_cast<float>(value), static_cast<float>(limit)};
  }
  // The ranking's winner: Chosen; the other qualified tracks name it.
  void ranked(FeatureRole role, const Track* best) {
    if (!out_ || !best) return;
    const RoleCheck winner = at(*best, role);
    for (const auto& t : tracks_) {
      RoleCheck& c = at(t, role);
      if (c.reason != VerdictReason::Outranked) continue;
      if (&t == best) {
        c.reason = VerdictReason::Chosen;
      } else {
        c.limit = winner.value;
        c.other = best->id;
      }
    }
  }
  void finish(const TrackLabels& labels) {
    if (!out_) return;
    for (TrackVerdict& v : *out_)
      for (const auto& [id, role] : labels)
        if (id == v.track_id) v.role = role;
  }

 private:
  RoleCheck& at(const Track& t, FeatureRole role) {
    return (*out_)[static_cast<std::size_t>(&t - tracks_.data())].checks[static_cast<std::size_t>(role)];
  }
  std::vector<TrackVerdict>* out_;
  const std::vector<Track>& tracks_;
};

}  // namespace

void TrackClassifier::classify(const std::vector<FeatureRole>& roles, const FeatureSet& features,
                               const std::vector<Track>& tracks, double size, const Eigen::Vector3d& facing,
                               TrackLabels& labels, std::vector<TrackVerdict>* verdicts,
                               const ClassifierCues& cues) const {
  // A label stays until its track is lost (the tracker drops it); a young
  // head's is chosen again each frame, and the head's, hands' and feet's
  // may give way below.
  std::erase_if(labels, [&](const auto& l) { return findTrack(tracks, l.first) == nullptr; });
  Verdicts why(verdicts, tracks);
  for (const auto& [id, role] : labels) why.set(*findTrack(tracks, id), role, VerdictReason::Kept);
  const auto has = [&](FeatureRole r) { return std::find(roles.begin(), roles.end(), r) != roles.end(); };
  if (!features.has_torso) {
    for (FeatureRole r : roles)
      if (!hasRole(labels, r)) why.setAll(r, VerdictReason::NoTorso);
    why.finish(labels);
    return;
  }
  const ClassifierParams& c = params_.classifiers;
  const auto wants = [&](FeatureRole r) {
    if (!has(r)) return false;
    if (const Track* holder = trackOf(labels, tracks, r)) {
      for (const auto& t : tracks)
        if (&t != holder) why.set(t, r, VerdictReason::RoleTaken, 0, 0, holder->id);
      return false;
    }
    return true;
  };
  // Free for role r: measured and not labelled; `v` records which failed
  // (`silent` only asks).
  Verdicts silent(nullptr, tracks);
  const auto free = [&](const Track& t, FeatureRole r, Verdicts& v) {
    return !v.fails(t, r, labelled(labels, t.id), VerdictReason::LabelledOther) &&
           !v.fails(t, r, t.state != TrackState::Measured, VerdictReason::Extrapolated);
  };
  const double limb_geodesic = params_.min_limb_geodesic * size;
  // A protrusion's tip (features.protrusions: a part clearly in front of the
  // body) is a hand on the chest, but also a shoulder or an upper arm seen
  // side-on, 0.3 m above the torso and nearer it in XZ than the head (it took
  // the head's label: docs/tracking.md, session 7). So it is never the head,
  // a foot or the manipulator's end, and a hand only where no extremum
  // qualifies and only while the fit faces the camera (cues.facing_camera);
  // a label already held stays on its track when the track goes
  // on through a protrusion (a hand moving onto the chest).
  const auto onProtrusion = [&](const Track& t) {
    return t.feature >= 0 && static_cast<std::size_t>(t.feature) < features.points.size() &&
           features.points[static_cast<std::size_t>(t.feature)].source == FeatureSource::Protrusion;
  };
  const auto notProtrusion = [&](const Track& t, FeatureRole r, Verdicts& v) {
    return !v.fails(t, r, onProtrusion(t), VerdictReason::Protrusion);
  };

  // The manual takes the highest track within head_max_xz_distance of the
  // torso. The torso (the mask's centroid) moves toward a raised or reaching
  // arm, so without the motion rule the nearest track in XZ within 2.5 times
  // that distance is taken instead, and only one well above the torso: a bump
  // near it (a shoulder, an elbow) must not win by being nearest in XZ.
  constexpr FeatureRole kHead = FeatureRole::Head;
  const double xz_limit = params_.by_motion ? c.head_max_xz_distance : kGeometricHeadReach * c.head_max_xz_distance;
  const double min_height = params_.by_motion ? 0.0 : kHeadMinHeight * size;
  const bool body_depth = !params_.by_motion && std::isfinite(cues.body_depth);
  const auto xzOf = [&](const Track& t) {
    return std::hypot(t.relative.x(), body_depth ? t.position.z() - cues.body_depth : t.relative.z());
  };
  // A head label younger than the lifetime is provisional (it started the
  // skeleton, ClassifierCues::waiting): chosen again each frame, the highest
  // candidate at least kYoungHeadAge frames old, since the tracker can move a
  // young id from the head to a shoulder as the person walks in (1.90 m,
  // synthetic:still).
  // (The manual's rules, fitting.classify_by_motion, keep the lifetime.)
  bool provisional = cues.waiting && !params_.by_motion;
  // Also when its track is extrapolated this frame (refused as not free):
  // kept there instead, the young label stayed on the stale track and 1.90 m
  // went 6.2 -> 6.9 cm.
  if (const Track* held = trackOf(labels, tracks, kHead);
      held && held->age < c.head_min_lifetime && !params_.by_motion) {
    std::erase_if(labels, [](const auto& l) { return l.second == kHead; });
    provisional = true;
  }
  const int head_age = provisional ? std::min(kYoungHeadAge, c.head_min_lifetime) : c.head_min_lifetime;
  const bool highest = params_.by_motion || provisional;
  const auto headCandidate = [&](const Track& t, Verdicts& v) {
    return free(t, kHead, v) && notProtrusion(t, kHead, v) &&
           !v.fails(t, kHead, t.age < head_age, VerdictReason::TooYoung, t.age, head_age) &&
           !v.fails(t, kHead, t.mean_speed > c.head_max_mean_speed, VerdictReason::TooFast, t.mean_speed,
                    c.head_max_mean_speed) &&
           !v.fails(t, kHead, -t.relative.y() <= min_height, VerdictReason::NotAboveTorso, -t.relative.y(), min_height) &&
           !v.fails(t, kHead, xzOf(t) > xz_limit, VerdictReason::TooFarXZ, xzOf(t), xz_limit);
  };

  // A head label can sit on a shoulder's bump: taken while the head's own
  // track was too young (its id changed), it stays while the bump lives.
  // It gives way to a free track that qualifies for the head and is clearly
  // higher.
  if (const Track* held = trackOf(labels, tracks, kHead); held && !params_.by_motion) {
    const double higher = kClearlyHigher * size;
    const bool head_waits = std::any_of(tracks.begin(), tracks.end(), [&](const Track& t) {
      return headCandidate(t, silent) && -t.relative.y() > -held->relative.y() + higher;
    });
    if (head_waits) std::erase_if(labels, [](const auto& l) { return l.second == kHead; });
  }

  if (wants(kHead)) {
    const Track* best = nullptr;
    double best_xz = 0;
    for (const auto& t : tracks) {
      if (!headCandidate(t, why)) continue;
      const double xz = xzOf(t);
      if (highest)
        why.qualified(t, kHead, VerdictRanking::HighestAboveTorso, -t.relative.y(), xz_limit);
      else
        why.qualified(t, kHead, VerdictRanking::NearestInXZ, xz, xz_limit);
      if (!best || (highest ? t.relative.y() < best->relative.y() : xz < best_xz)) {
        best = &t;
        best_xz = xz;
      }
    }
    why.ranked(kHead, best);
    if (best) labels.emplace_back(best->id, FeatureRole::Head);
  }

  // Left and right across the body: the person's right is the facing
  // direction crossed with up (the torso -> head line; without a head role,
  // the lower body, the vertical).
  const Track* head = trackOf(labels, tracks, FeatureRole::Head);
  const bool head_role = std::find(roles.begin(), roles.end(), FeatureRole::Head) != roles.end();
  // Hands wait for the head, one that has lived the head's lifetime (a
  // younger one may already carry the skeleton: ClassifierCues::waiting).
  const bool hands_wait = head_role && (!head || head->age < c.head_min_lifetime);
  const Eigen::Vector3d right = bodyRight(features, head, facing);
  // How far a track lies on `role`'s side of the body (metres; negative:
  // across), the person's right being `toward`. Crossed hands belong across.
  const auto sideAlong = [&](FeatureRole role, const Track& t, const Eigen::Vector3d& toward) {
    const double s = towardRight(t, features, toward);
    const bool crossed = cues.hands_crossed && (role == FeatureRole::LeftHand || role == FeatureRole::RightHand);
    return isLeft(role) != crossed ? -s : s;
  };
  const auto sideOf = [&](FeatureRole role, const Track& t) { return sideAlong(role, t, right); };
  const auto sideMatches = [&](FeatureRole role, const Track& t) { return sideOf(role, t) > 0; };
  // The same as if the person faced the camera square on.
  const Eigen::Vector3d right_facing_camera = bodyRight(features, head, Eigen::Vector3d(0, 0, -1));
  const auto sideFacingCamera = [&](FeatureRole role, const Track& t) {
    return sideAlong(role, t, right_facing_camera);
  };
  // The side check with its verdict: metres toward the person's right.
  const auto wrongSide = [&](FeatureRole role, const Track& t, Verdicts& v) {
    return v.fails(t, role, !sideMatches(role, t), VerdictReason::WrongSide, towardRight(t, features, right));
  };
  // Crossed forearms on the chest leave the hands no extremum, and the bumps
  // of the shoulders took the hand labels for the hold (synthetic:cross_arms:
  // hands 20-40 cm off, at the shoulders): a track at a fitted shoulder is
  // no hand.
  const double at_shoulder = kAtShoulder * size;
  const auto shoulderDistance = [&](const Track& t) {
    if (!cues.has_shoulders) return std::numeric_limits<double>::infinity();
    const Eigen::Vector3d p = t.position.cast<double>();
    return std::min((p - cues.shoulders[0]).norm(), (p - cues.shoulders[1]).norm());
  };
  const auto atShoulder = [&](const Track& t) { return shoulderDistance(t) < at_shoulder; };
  // `protrusions`: a protrusion's tip may qualify (only where no extremum does, facing the camera).
  const auto handCandidate = [&](FeatureRole role, const Track& t, Verdicts& v, bool protrusions = false) {
    return free(t, role, v) && (protrusions || notProtrusion(t, role, v)) &&
           !v.fails(t, role, atShoulder(t), VerdictReason::AtShoulder, shoulderDistance(t), at_shoulder) &&
           !v.fails(t, role, t.age < c.hand_min_lifetime, VerdictReason::TooYoung, t.age, c.hand_min_lifetime) &&
           !v.fails(t, role, t.relative.y() > c.hand_torso_height_tolerance, VerdictReason::TooLow, t.relative.y(),
                    c.hand_torso_height_tolerance) &&
           !wrongSide(role, t, v) &&
           (params_.by_motion ? !v.fails(t, role, t.summed_speed < c.hand_min_summed_rel_mean_speed,
                                         VerdictReason::TooSlow, t.summed_speed, c.hand_min_summed_rel_mean_speed)
                              : !v.fails(t, role, t.geodesic < limb_geodesic, VerdictReason::NearCentre, t.geodesic,
                                         limb_geodesic));
  };

  // A hand label can sit on the wrong track: given while the hands were
  // crossed (or side-on) it is on the other hand once they part; given to a
  // shoulder's bump while the hand lay against the body, it stays there once
  // the hand hangs free; given while walking in side-on, it stays on a lost
  // track while the hand swings free. A label gives way to a free, qualifying
  // track on its side when its own track is clearly across the body, or much
  // nearer the centre along the body. Crossed hands (ClassifierCues::
  // hands_crossed) are checked against the sides turned round.
  const double across = kClearlyAcross * size;
  const double farther = kClearlyFarther * size;
  for (FeatureRole role : {FeatureRole::LeftHand, FeatureRole::RightHand}) {
    const Track* held = trackOf(labels, tracks, role);
    if (!held) continue;
    const bool held_lost = held->state != TrackState::Measured;
    // Far below where a hand can be: the tracker moved the id to a foot.
    if (!held_lost && held->relative.y() > c.hand_torso_height_tolerance + kClearlyBelow * size) {
      std::erase_if(labels, [&](const auto& l) { return l.second == role; });
      continue;
    }
    // At a shoulder: the tracker moved the id from the hand to the shoulder's bump.
    if (!held_lost && atShoulder(*held)) {
      std::erase_if(labels, [&](const auto& l) { return l.second == role; });
      continue;
    }
    // A lost hand's label moves on to a hand born since it was lost, clearly
    // on its side both as the fit faces and as if facing the camera square
    // on, that reaches about as far along the body. Both sides are asked:
    // the fit's yaw is itself unsure while a hand is missing (it stood 45-61
    // degrees round after switches of the real stills), and the camera's is
    // wrong side-on. Left to expire with its track, the label stayed
    // tracking.lifespan frames where the hand was last seen (the real stills
    // played one after another: both hands 10 frames inferred off their
    // fists at each switch; docs/fitting.md). A track older than the loss
    // is taken for another part of the body. Like a new label, it waits for
    // the head.
    if (held_lost && !hands_wait) {
      const double least = held->geodesic - kAboutAsFar * size;
      const Track* heir = nullptr;
      for (const auto& t : tracks) {
        if (!handCandidate(role, t, silent) || t.age > held->lost_frames || sideOf(role, t) <= across ||
            sideFacingCamera(role, t) <= across || t.geodesic <= least)
          continue;
        if (!heir || t.geodesic > heir->geodesic) heir = &t;
      }
      if (heir) {
        const int lost_id = held->id;
        for (auto& label : labels)
          if (label.second == role) label.first = heir->id;
        why.tookLostLabel(*heir, role, heir->geodesic, least, lost_id);
        continue;
      }
    }
    const bool held_across = sideOf(role, *held) < -across;
    const bool better_waits = std::any_of(tracks.begin(), tracks.end(), [&](const Track& t) {
      if (!handCandidate(role, t, silent)) return false;
      const bool clearly_on_side = sideOf(role, t) > across;
      const bool clearly_farther = t.geodesic > held->geodesic + farther;
      // A lost hand's track holds where it was last seen, so its side says
      // little: it gives way only to a free hand that is also clearly on its
      // side (the side alone swaps the hands after a turn).
      if (held_lost) return clearly_on_side && clearly_farther;
      return (held_across && clearly_on_side) || clearly_farther;
    });
    if (better_waits) std::erase_if(labels, [&](const auto& l) { return l.second == role; });
  }

  const auto footCandidate = [&](FeatureRole role, const Track& t, Verdicts& v) {
    return free(t, role, v) && notProtrusion(t, role, v) &&
           !v.fails(t, role, t.age < c.foot_min_lifetime, VerdictReason::TooYoung, t.age, c.foot_min_lifetime) &&
           !v.fails(t, role, t.relative.y() < c.foot_torso_height_tolerance, VerdictReason::NotBelowTorso,
                    t.relative.y(), c.foot_torso_height_tolerance) &&
           !wrongSide(role, t, v);
  };
  // A foot label given walking in side-on (told by depth) or while the legs
  // crossed can sit on the other foot once the person faces the camera, and
  // stays: the left foot's label on the right foot, no right foot at all and
  // the pelvis pulled 12 cm sideways (synthetic:still, full body). It gives
  // way, as a hand's across the body does, to a free foot clearly on its
  // side. In a model with a head, only once the head tells the sides; the
  // lower body has only its own yaw to tell them by, and a flip at the turn
  // to the camera left it side-on with the feet swapped for good (all clips,
  // five heights: 8.8/16.3/7.5/10.0/23.6 -> 9.0/8.0/7.5/10.6/14.3 cm; in
  // session 6 the same rule had cost demo 14.9 -> 21.8 cm, now 6.9 -> 7.0).
  const double foot_across = kFootClearlyAcross * size;
  for (FeatureRole role : {FeatureRole::LeftFoot, FeatureRole::RightFoot}) {
    const Track* held = trackOf(labels, tracks, role);
    if ((head_role && !head) || !held || held->state != TrackState::Measured || sideOf(role, *held) >= -foot_across) continue;
    const bool better_waits = std::any_of(tracks.begin(), tracks.end(), [&](const Track& t) {
      return footCandidate(role, t, silent) && sideOf(role, t) > foot_across;
    });
    if (better_waits) std::erase_if(labels, [&](const auto& l) { return l.second == role; });
  }

  for (FeatureRole role : {FeatureRole::LeftHand, FeatureRole::RightHand}) {
    if (!wants(role)) continue;
    if (hands_wait) {
      // (value / limit: the young head's age and the lifetime)
      why.setAll(role, VerdictReason::WaitsForHead, -1, head ? head->age : 0, head ? c.head_min_lifetime : 0);
      continue;
    }
    const Track* best = nullptr;
    // Extrema first (a protrusion's tip records its verdict); protrusions'
    // tips only where no extremum qualifies, and only facing the camera.
    for (const bool protrusions : {false, true}) {
      if (protrusions && !cues.facing_camera) break;
      for (const auto& t : tracks) {
        if ((protrusions && !onProtrusion(t)) || !handCandidate(role, t, why, protrusions)) continue;
        why.qualified(t, role, VerdictRanking::FarthestAlongBody, t.geodesic, limb_geodesic);
        if (!best || t.geodesic > best->geodesic) best = &t;
      }
      if (best) break;
    }
    why.ranked(role, best);
    if (best) labels.emplace_back(best->id, role);
  }

  for (FeatureRole role : {FeatureRole::LeftFoot, FeatureRole::RightFoot}) {
    if (!wants(role)) continue;
    const Track* best = nullptr;
    for (const auto& t : tracks) {
      if (!footCandidate(role, t, why)) continue;  // free, old enough, beneath the torso, on its side
      why.qualified(t, role, VerdictRanking::Lowest, t.relative.y(), c.foot_torso_height_tolerance);
      if (!best || t.relative.y() > best->relative.y()) best = &t;
    }
    why.ranked(role, best);
    if (best) labels.emplace_back(best->id, role);
  }

  if (wants(FeatureRole::Effector)) {
    constexpr FeatureRole kEnd = FeatureRole::Effector;
    const Track* best = nullptr;
    for (const auto& t : tracks) {
      if (!free(t, kEnd, why) || !notProtrusion(t, kEnd, why)) continue;
      if (why.fails(t, kEnd, t.age < c.manipulator_min_lifetime, VerdictReason::TooYoung, t.age,
                    c.manipulator_min_lifetime))
        continue;
      if (why.fails(t, kEnd, t.relative.y() > c.manipulator_torso_height_tolerance, VerdictReason::TooLow,
                    t.relative.y(), c.manipulator_torso_height_tolerance))
        continue;
      if (params_.by_motion) {
        if (why.fails(t, kEnd, t.summed_speed < c.manipulator_min_summed_rel_mean_speed, VerdictReason::TooSlow,
                      t.summed_speed, c.manipulator_min_summed_rel_mean_speed) ||
            why.fails(t, kEnd, t.speed < c.manipulator_min_rel_speed, VerdictReason::TooSlowNow, t.speed,
                      c.manipulator_min_rel_speed))
          continue;
      } else if (why.fails(t, kEnd, t.geodesic < limb_geodesic, VerdictReason::NearCentre, t.geodesic, limb_geodesic)) {
        continue;
      }
      why.qualified(t, kEnd, VerdictRanking::FarthestAlongBody, t.geodesic, limb_geodesic);
      if (!best || t.geodesic > best->geodesic) best = &t;
    }
    why.ranked(kEnd, best);
    if (best) labels.emplace_back(best->id, FeatureRole::Effector);
  }
  why.finish(labels);
}

bool TrackClassifier::feetAcross(const std::vector<FeatureRole>& roles, const FeatureSet& features,
                                 const std::vector<Track>& tracks, double size, const Eigen::Vector3d& facing,
                                 const TrackLabels& labels) const {
  if (!features.has_torso) return false;
  const Track* left_foot = trackOf(labels, tracks, FeatureRole::LeftFoot);
  const Track* right_foot = trackOf(labels, tracks, FeatureRole::RightFoot);
  if (!left_foot || !right_foot || left_foot->state != TrackState::Measured ||
      right_foot->state != TrackState::Measured)
    return false;
  // With a head role, the sides wait for the head (as the feet's give-way does).
  const Track* head = trackOf(labels, tracks, FeatureRole::Head);
  if (!head && std::find(roles.begin(), roles.end(), FeatureRole::Head) != roles.end()) return false;
  const Eigen::Vector3d body_right = bodyRight(features, head, facing);
  const double across = kFootClearlyAcross * size;
  return towardRight(*left_foot, features, body_right) > across &&
         towardRight(*right_foot, features, body_right) < -across;
}

}  // namespace opensf
