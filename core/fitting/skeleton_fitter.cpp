#include "core/fitting/skeleton_fitter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>

#include "core/util/error.h"

namespace opensf {
namespace {

// Energy weights: features are the strongest evidence, paths next, the body
// cloud only keeps inner joints inside the body.
constexpr double kFeatureWeight = 1.0;
constexpr double kExtrapolatedWeight = 0.5;
constexpr double kPathWeight = 0.5;
constexpr double kCloudWeight = 0.3;
// A joint's residual below this counts as supported by the data (metres).
constexpr double kSupportedDistance = 0.1;
// The pull of the root's yaw toward the walking direction, per squared
// radian: 30 degrees off cost what a feature 12 cm off does.
constexpr double kHeadingWeight = 0.05;
// Smoothing of the walking velocity (weight of the new frame).
constexpr float kWalkSmoothing = 0.3f;
constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

Eigen::Vector3d toDouble(const Eigen::Vector3f& v) { return v.cast<double>(); }

// The same facing as `yaw` (degrees), the turn nearest `centre` (270 is -90).
double nearestTurn(double yaw, double centre) { return yaw + 360 * std::round((centre - yaw) / 360); }

// A body surface point moved `depth` metres further along its camera ray:
// joints lie inside the body, behind the surface the camera sees.
Eigen::Vector3d behindSurface(const Eigen::Vector3f& surface, double depth) {
  const Eigen::Vector3d p = toDouble(surface);
  const double n = p.norm();
  return n > 0 ? p + p / n * depth : p;
}

// The body surface seen through the pixel of `joint`: a depth quantile of
// the user's pixels in a window of half-size `half_m` metres (at least 2
// pixels) there; false off the body.
bool surfaceUnder(const FitInput& in, const Eigen::Vector3d& joint, double half_m, double quantile,
                  Eigen::Vector3f& surface) {
  if (joint.z() <= 0 || in.depth.empty() || in.segment.user_mask.empty()) return false;
  const Eigen::Vector2f px = in.camera.project(joint.cast<float>());
  const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
  constexpr int kSide = 9;  // samples per side of the window, at most
  const int half = std::max(2, static_cast<int>(half_m * in.camera.fx / joint.z()));
  const int step = std::max(1, (2 * half + kSide - 1) / kSide);
  // The step can leave more than kSide samples a side (half = 9, 13, ...):
  // the window is then cut at kSide * kSide samples, its last rows short.
  std::array<std::uint16_t, kSide * kSide> window;
  int n = 0;
  for (int y = v - half; y <= v + half && n < kSide * kSide; y += step) {
    if (y < 0 || y >= in.depth.rows) continue;
    for (int x = u - half; x <= u + half && n < kSide * kSide; x += step) {
      if (x < 0 || x >= in.depth.cols || !in.segment.user_mask(y, x) || !in.depth(y, x)) continue;
      window[n++] = in.depth(y, x);
    }
  }
  if (n < 5) return false;
  const int k = std::min(n - 1, static_cast<int>(n * quantile));
  std::nth_element(window.begin(), window.begin() + k, window.begin() + n);
  surface = in.camera.backProject(px.x(), px.y(), window[k] * 0.001f);
  return true;
}

// How far the user's feet reach toward the camera in front of the shins
// (metres; camera y taken as the vertical): facing the camera the toes do
// (synthetic clips: 6 cm at 1.75 m, 10 cm at 1.90 m, but only 2 cm at
// 1.60 m); side-on or from behind 2-4 cm. NaN when
// the feet are not in view. The buffers are scratch.
double toeReach(const std::vector<Eigen::Vector3f>& points, std::vector<float>& shins, std::vector<float>& feet) {
  if (points.size() < 200) return std::numeric_limits<double>::quiet_NaN();
  shins.clear();
  for (const auto& p : points) shins.push_back(p.y());
  // The floor under the feet: a high quantile of the heights, so a stray
  // reading below the feet does not set it.
  const std::size_t k = shins.size() - 1 - shins.size() / 200;
  std::nth_element(shins.begin(), shins.begin() + k, shins.end());
  const float lowest = shins[k];
  shins.clear();
  feet.clear();
  for (const auto& p : points) {
    const float above = lowest - p.y();
    if (above < 0.06f) feet.push_back(p.z());
    else if (above > 0.25f && above < 0.45f) shins.push_back(p.z());
  }
  if (feet.size() < 30 || shins.size() < 30) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(shins.begin(), shins.begin() + shins.size() / 2, shins.end());
  std::nth_element(feet.begin(), feet.begin() + feet.size() / 10, feet.end());
  return shins[shins.size() / 2] - feet[feet.size() / 10];
}

float confidenceFromDistance(double d) { return static_cast<float>(std::clamp(1.0 - d / 0.2, 0.5, 1.0)); }

}  // namespace

void SkeletonFitter::setParams(const Params& params) {
  const SkeletonModel& model = skeletonModel(params.fitting.skeleton);  // throws on an unknown name
  if (params.fitting.minimizer != "ccd" && params.fitting.minimizer != "lm")
    throw Error("unknown fitting.minimizer '" + params.fitting.minimizer + "' (expected ccd or lm)");
  if (model_ != &model) {
    model_ = &model;
    kinematics_ = std::make_unique<SkeletonKinematics>(model);
    problem_ = std::make_unique<PoseProblem>(*kinematics_);
    state_ = {};  // a pose of another model means nothing
    // The model's output joints (hidden pivots left out, bones renumbered)
    // and its effector roles, once per model rather than per frame.
    roles_ = model.roles();
    head_role_ = std::find(roles_.begin(), roles_.end(), FeatureRole::Head) != roles_.end();
    yaw_dof_ = -1;
    for (int i = 0; i < kinematics_->sizeIndex() && yaw_dof_ < 0; ++i)
      if (kinematics_->dofJoint(i) == 0 && kinematics_->dof(i).kind == DofKind::RotateY) yaw_dof_ = i;
    shoulder_joints_ = {model.find("left_shoulder"), model.find("right_shoulder")};
    unfitted_joints_.clear();
    std::vector<int> output_index(model.joints.size(), -1);
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      if (model.joints[j].hidden) continue;
      output_index[j] = static_cast<int>(unfitted_joints_.size());
      SkeletonJoint sj;
      sj.name = model.joints[j].name;
      const int p = model.joints[j].display_parent;
      sj.parent = p >= 0 ? output_index[p] : -1;  // parents come before children
      unfitted_joints_.push_back(sj);
    }
  }
  params_ = params;
  classifier_.setParams({params.classifiers, params.fitting.classify_by_motion, params.fitting.limb_min_geodesic});
  const FittingParams& f = params.fitting;
  nearest_.setParams({f.nn_depth_step, f.nn_depth_max_leaf_size, f.nn_geo_step, f.nn_geo_max_leaf_size,
                      f.nn_geo_cutoff_factor});
}

void SkeletonFitter::updateWalk(const FeatureSet& features, const std::optional<Eigen::Vector3f>& body) {
  if (state_.has_torso) {
    const Eigen::Vector3f step = features.torso - state_.torso;
    state_.walk = (1 - kWalkSmoothing) * state_.walk + kWalkSmoothing * Eigen::Vector2f(step.x(), step.z());
  }
  state_.torso = features.torso;
  state_.has_torso = true;
  // The body's motion: the mean of the user's points, which no single
  // pixel's depth moves (the torso point jumps 10-15 cm when it falls on a
  // swinging arm, which reads as walking away for a few frames).
  if (!body) {  // a gap: the motion starts again after it
    state_.has_body = false;
    state_.body_walk.setZero();
    state_.body_rise = 0;
    state_.away_frames = 0;
    return;
  }
  if (state_.has_body) {
    const Eigen::Vector3f step = *body - state_.body;
    state_.body_walk = (1 - kWalkSmoothing) * state_.body_walk + kWalkSmoothing * Eigen::Vector2f(step.x(), step.z());
    state_.body_rise = (1 - kWalkSmoothing) * state_.body_rise + kWalkSmoothing * step.y();
  }
  state_.body = *body;
  state_.has_body = true;
}

// The root yaw's window and the walking heading's pull. The window turns
// round (the back to the camera) once the body has walked away for
// kAwayFrames frames in a row with the fit already turned side-on, and back
// when it walks toward the camera or across (standing, the two hypotheses
// turn it too: turnOnPastSideOn, tryFacingTheCameraWithHandsSwapped). Walking, the body keeps its
// height; a squat or a bend also moves the points' mean back (synthetic:demo's
// squat read as walking away and turned a person facing the camera round).
void SkeletonFitter::updateHeading(PoseProblem& problem) {
  problem.heading_dof = yaw_dof_;
  problem.heading_weight = 0;
  if (yaw_dof_ < 0) return;
  // Facing (-sin yaw, -cos yaw) along a walk: 0 toward the camera, +-180 away.
  const auto facingAlong = [](const Eigen::Vector2f& w) { return std::atan2(-w.x(), -w.y()) * kDegreesPerRadian; };
  const double body_speed = state_.body_walk.norm();
  const bool body_walking = params_.fitting.heading_from_walk && body_speed > kWalkingSpeed &&
                            std::abs(state_.body_rise) < kWalkingRise * body_speed;
  const double body_yaw = facingAlong(state_.body_walk);
  state_.away_frames = body_walking && std::abs(body_yaw) > 180 - kWalkingAway ? state_.away_frames + 1 : 0;
  double centre = state_.heading_centre;
  if (centre == 0 && state_.away_frames >= kAwayFrames && std::abs(state_.pose[yaw_dof_]) > kTurnedAway)
    centre = state_.pose[yaw_dof_] >= 0 ? 180 : -180;  // round on the side the fit is turned to
  else if (centre != 0 && body_walking && std::abs(body_yaw) < 180 - kWalkingNotAway)
    centre = 0;
  if (centre != state_.heading_centre) {
    state_.pose[yaw_dof_] = nearestTurn(state_.pose[yaw_dof_], centre);
    setHeadingCentre(centre);
  }
  problem.heading_centre = state_.heading_centre;
  problem.clamp(state_.pose);
  // Only while the points' mean walks too: the torso point jumps by 10 cm
  // or more as a body turns side-on on the spot, and its pull turned such
  // fits to face the camera (synthetic:turn at 1.80 m, frame 128: 0.040
  // metres per frame against the mean's 0.007). Tried alone (session 11)
  // this was worse: those pulls had hidden the far shoulder's pull toward
  // the camera, which computeTargets now leaves out.
  if (body_walking && state_.walk.norm() > kWalkingSpeed) {
    // Facing along the walk, as the facing nearest the window's centre,
    // within the window. Walking away in the window facing the camera, the
    // pull goes to its nearest limit, side-on (a model free to turn round
    // flips front for back on still people; measured against no pull there:
    // better on synthetic:turn and demo, worse on walk).
    const double heading = nearestTurn(facingAlong(state_.walk), problem.heading_centre);
    problem.heading = std::clamp(heading, problem.dofMin(yaw_dof_), problem.dofMax(yaw_dof_));
    problem.heading_weight = kHeadingWeight;
  }
}

bool SkeletonFitter::facingCamera() const {
  return yaw_dof_ < 0 || std::abs(state_.pose[yaw_dof_]) < kCrossingYaw;
}

// The direction the torso faces (camera frame, unit): -z turned by the root's yaw.
Eigen::Vector3d SkeletonFitter::facing(const PoseVector& pose) const {
  if (yaw_dof_ < 0) return {0, 0, -1};
  const double yaw = pose[yaw_dof_] / kDegreesPerRadian;
  return {-std::sin(yaw), 0, -std::cos(yaw)};
}

void SkeletonFitter::computeTargets(const FitInput& in, const PosedJoints& posed, double size) {
  const auto& joints = model_->joints;
  auto& targets = problem_->targets;
  targets.assign(joints.size(), {});
  evidence_.assign(joints.size(), Evidence::None);
  const Eigen::Vector3d torso = posed.position[0];
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointDef& def = joints[j];
    JointTarget& t = targets[j];
    Eigen::Vector3f found;
    switch (def.energy) {
      case JointEnergy::Feature: {
        const Track* track = trackOf(state_.labels, in.tracks, def.role);
        if (track && track->state == TrackState::Measured) {
          t = {true, true, behindSurface(track->position, def.radius * size), kFeatureWeight};
          // A head younger than its lifetime (it started the skeleton:
          // ClassifierCues::waiting) is not yet the manual's head: inferred.
          const bool young_head =
              def.role == FeatureRole::Head && track->age < params_.classifiers.head_min_lifetime;
          evidence_[j] = young_head ? Evidence::Extrapolated : Evidence::Measured;
          break;
        }
        // Extrapolators: the head goes to the topmost, a hand in front of the
        // body to the foremost of its nearest body points. Only a hand seen
        // before: walking in side-on, the far hand not yet labelled hangs in
        // front of the torso in the pose and went to the near side's points
        // (synthetic:still, frames 47-50: 57-61 cm off). And only a hand
        // over the body (kHandReach): after a jump its place in the pose is
        // empty, and the right hand went across to the raised left arm (the
        // real stills, the fourth switch: the fit turned 61 degrees round and
        // the left hand was never labelled).
        const Eigen::Vector3f tip = posed.tip[j].cast<float>();
        const bool seen = (state_.seen_roles >> static_cast<unsigned>(def.role)) & 1u;
        if (def.role == FeatureRole::Head && nearest_.topmostNearInCloud(tip, found)) {
          t = {true, true, toDouble(found), kExtrapolatedWeight};
          evidence_[j] = Evidence::Extrapolated;
        } else if ((def.role == FeatureRole::LeftHand || def.role == FeatureRole::RightHand) && seen &&
                   posed.position[j].z() < torso.z() &&
                   nearest_.foremostNearInCloud(posed.position[j].cast<float>(),
                                                static_cast<float>(kHandReach * size), found)) {
          t = {true, false, behindSurface(found, 0.02 * size), kExtrapolatedWeight};
          evidence_[j] = Evidence::Extrapolated;
        }
        break;
      }
      case JointEnergy::GeodesicPath:
        if (nearest_.meanNearestOnPath(pathSlot(def.path_role), posed.position[j].cast<float>(),
                                       def.free_past_path_end, found)) {
          t = {true, false, behindSurface(found, def.radius * size), kPathWeight};
          evidence_[j] = Evidence::Measured;
          break;
        }
        [[fallthrough]];  // no path: the body cloud keeps it inside the body
      case JointEnergy::BodyCloud:
        // The body surface under the joint's projection (behind it the
        // joint): nearest neighbours would pull a torso joint sideways to
        // an arm hanging close by. The far quartile, and for the root a
        // window over its whole body part: an arm swinging or crossed in
        // front must not drag the torso toward the camera (measured: 8.1 ->
        // 6.4 cm over all clips, with the hand labels' hand-over; the wide
        // window on the shoulders too did worse). A joint that may be hidden
        // is held only from the front: side-on, the surface under the far
        // shoulder is the near one's, and pulling it there turned the fit
        // toward the camera (synthetic:turn, frame 130, the person at -81
        // degrees: the far shoulder's term cost twice as much at -80 as at
        // -60, where the fit went).
        if (def.energy == JointEnergy::BodyCloud &&
            surfaceUnder(in, posed.position[j], j == 0 ? def.radius * size : 0.0, 0.75, found)) {
          t = {true, false, behindSurface(found, def.radius * size), kCloudWeight};
          t.free_behind = def.may_be_hidden;
          evidence_[j] = Evidence::Measured;
          break;
        }
        if (nearest_.meanNearestInCloud(posed.position[j].cast<float>(), found)) {
          t = {true, false, behindSurface(found, def.radius * size), kCloudWeight};
          evidence_[j] = def.energy == JointEnergy::BodyCloud ? Evidence::Measured : Evidence::Extrapolated;
        }
        break;
      case JointEnergy::None:
        break;
    }
  }
}

void SkeletonFitter::process(const FitInput& in, SkeletonResult& out) {
  const auto& joints = model_->joints;
  out.model = model_->name;
  out.fitted = false;
  out.labels.clear();
  out.verdicts.clear();
  out.pose.clear();
  out.energy = 0;
  out.yaw_window_centre = 0;
  out.yaw = 0;
  out.iterations = 0;
  out.joints = unfitted_joints_;  // names and bones; assigning reuses the storage

  // No user, or another one: forget the skeleton.
  if (!in.features.has_torso || in.segment.user_id == 0) {
    state_ = {};
    return;
  }
  if (state_.engaged && in.segment.user_id != state_.user_id) state_ = {};
  // A state restored from another model (the skeleton changed while paused)
  // means nothing here (lower and simple even have poses of one length),
  // nor, waiting, do labels of roles this model lacks: start again.
  if (state_.engaged && (state_.model != model_ || state_.pose.size() != kinematics_->size())) state_ = {};
  if (!state_.engaged && std::any_of(state_.labels.begin(), state_.labels.end(), [&](const auto& l) {
        return std::find(roles_.begin(), roles_.end(), l.second) == roles_.end();
      }))
    state_ = {};

  std::optional<Eigen::Vector3f> body;  // the mean of the user's points
  if (!in.segment.points.empty()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& p : in.segment.points) sum += p.cast<double>();
    body = (sum / static_cast<double>(in.segment.points.size())).cast<float>();
  }
  ClassifierCues cues;
  if (body) cues.body_depth = body->z();

  const SkeletonKinematics& kin = *kinematics_;
  bool first = false;
  if (!state_.engaged) {
    // A person walking in shows a leg or an arm first: a skeleton put on
    // that stayed there until the head came (synthetic clips at 1.60 m,
    // frames 33-45: every joint 70-80 cm off, on the leading leg). So the
    // skeleton waits, its labels kept, until an end effector is labelled,
    // and the head where the model has one (the manual's fitting waits
    // for the head and both hands).
    if (in.segment.user_id != state_.user_id) state_ = {.user_id = in.segment.user_id};
    cues.waiting = true;
    classifier_.classify(roles_, in.features, in.tracks, 1.0, Eigen::Vector3d(0, 0, -1), state_.labels,
                         &out.verdicts, cues);
    cues.waiting = false;
    if (state_.labels.empty() || (head_role_ && !hasRole(state_.labels, FeatureRole::Head))) {
      for (const auto& [id, role] : state_.labels) out.labels.push_back({id, featureRoleName(role)});
      return;
    }
    state_.engaged = true;
    state_.model = model_;
    state_.pose = kin.restPose(behindSurface(in.features.torso, 0.1), 1.0);
    first = true;
  }
  updateWalk(in.features, body);
  PoseProblem& problem = *problem_;
  updateHeading(problem);
  const double size = state_.pose[kin.sizeIndex()];
  cues.hands_crossed = state_.crossing.crossed;
  // Last frame's shoulders, where the fit had them and faced the camera:
  // turning, a shoulder fitted 20-30 cm off refused the hand beside it
  // (synthetic:walk at 1.60 m, frame 140, the hands then swapped).
  cues.facing_camera = facingCamera();
  if (state_.shoulders_tracked && shoulder_joints_[0] >= 0 && shoulder_joints_[1] >= 0 && cues.facing_camera) {
    kin.forward(state_.pose, posed_);
    cues.has_shoulders = true;
    cues.shoulders = {posed_.position[shoulder_joints_[0]], posed_.position[shoulder_joints_[1]]};
  }
  classifier_.classify(roles_, in.features, in.tracks, size, facing(state_.pose), state_.labels,
                        &out.verdicts, cues);
  exchangeFeetAcrossTheBody(in, size, out);
  followCrossedHands(in, out);
  for (const auto& l : state_.labels) state_.seen_roles |= 1u << static_cast<unsigned>(l.second);

  nearest_.setCloud(in.depth, in.segment.user_mask, in.segment.user_pixels, in.camera);
  for (const auto& j : joints)
    if (j.energy == JointEnergy::Feature) buildPath(in, j.role);

  problem.previous = state_.pose;
  problem.optimise_size = params_.fitting.ccd_minimize_size && model_->optimise_size;
  problem.size_prior = params_.fitting.size_prior;
  sizeFromFeet(in, problem);
  PoseVector pose = state_.pose;
  const int rounds = first ? std::max(params_.fitting.ccd_max_iter, kFirstFrameRounds) : params_.fitting.ccd_max_iter;
  minimise(in, pose, rounds, out);
  if (yaw_dof_ >= 0) {  // turned side-on since it last faced the camera: it may have turned round
    const double turned = std::abs(pose[yaw_dof_]);
    if (turned >= kTurnedRoundYaw) state_.turned_round = true;
    if (turned < kTurnedYaw) state_.turned_round = false;
    const bool off_centre = std::abs(pose[yaw_dof_] - state_.heading_centre) >= kTurningYaw;
    state_.off_centre_frames = off_centre ? state_.off_centre_frames + 1 : 0;
  }
  tryFacingTheCameraWithHandsSwapped(in, pose, out);
  turnOnPastSideOn(in, pose, out);
  state_.pose = pose;
  kin.forward(pose, posed_);
  report(in, posed_, out);
}

// Hands that pass each other in front of the body come back from the
// tracker on their own sides (hand_crossing.h): the labels follow the hands.
void SkeletonFitter::followCrossedHands(const FitInput& in, SkeletonResult& out) {
  const Track* head = trackOf(state_.labels, in.tracks, FeatureRole::Head);
  if (!head) return;
  const Eigen::Vector3d torso = toDouble(in.features.torso);
  const Eigen::Vector3d right = bodyRight(in.features, head, facing(state_.pose));
  if (followHandCrossing(state_.crossing, state_.labels, in.tracks, torso, right, state_.pose[kinematics_->sizeIndex()],
                         facingCamera()))
    swapHandVerdicts(out.verdicts);
}

void SkeletonFitter::minimise(const FitInput& in, PoseVector& pose, int rounds, SkeletonResult& out) {
  const SkeletonKinematics& kin = *kinematics_;
  PoseProblem& problem = *problem_;
  const bool lm = params_.fitting.minimizer == "lm";
  for (int round = 0; round < rounds; ++round) {
    kin.forward(pose, posed_);
    computeTargets(in, posed_, pose[kin.sizeIndex()]);
    const double before = problem.energy(pose);
    MinimiserReport r;
    if (lm) {
      r = minimiseLm(problem, pose, 20 * (kin.size() + 1));
    } else {
      // CCD sweeps until a sweep gains less than the change threshold (relative).
      double e = before;
      for (int sweep = 0; sweep < kMaxCcdSweeps; ++sweep) {
        const MinimiserReport s = minimiseCcd(problem, pose);
        r.iterations += s.iterations;
        r.energy = s.energy;
        const bool settled = e - s.energy <= params_.fitting.ccd_change_thresh * e;
        e = s.energy;
        if (settled) break;
      }
    }
    out.iterations += r.iterations;
    out.energy = static_cast<float>(r.energy);
    if (before - r.energy <= params_.fitting.ccd_change_thresh * before) break;
  }
}

double SkeletonFitter::dataEnergy(const FitInput& in, const PoseVector& pose) {
  PoseProblem& problem = *problem_;
  kinematics_->forward(pose, posed_);
  computeTargets(in, posed_, pose[kinematics_->sizeIndex()]);
  const double angle = problem.angle_pull, size = problem.size_pull, heading = problem.heading_weight;
  const double prior = problem.size_prior;
  problem.angle_pull = problem.size_pull = problem.heading_weight = problem.size_prior = 0;
  const double e = problem.energy(pose);
  problem.angle_pull = angle;
  problem.size_pull = size;
  problem.size_prior = prior;
  problem.heading_weight = heading;
  return e;
}

void SkeletonFitter::buildPath(const FitInput& in, FeatureRole role) {
  const Track* track = trackOf(state_.labels, in.tracks, role);
  nearest_.buildPath(pathSlot(role), in.features, track ? track->feature : -1, in.geodesic);
}

void SkeletonFitter::swapHandLabels(const FitInput& in) {
  opensf::swapHandLabels(state_.labels);
  buildPath(in, FeatureRole::LeftHand);
  buildPath(in, FeatureRole::RightHand);
}

// The yaw window's centre; a new window starts the count of frames off it.
void SkeletonFitter::setHeadingCentre(double centre) {
  state_.heading_centre = centre;
  state_.off_centre_frames = 0;
}

// A hypothesis: `from` turned to the middle of the yaw window around
// `heading_centre` (into hypothesis_pose_) and fitted there, anchored at that
// start. The pull toward last frame's pose would hold it back to the fit it
// competes with, up to half a turn away (synthetic:turn at 1.80 m, frames
// 244-249: facing the camera, the hypothesis scored 6-7 times the settled
// back view's energy after 3 rounds pulled back toward it, and the hands
// stayed swapped to the clip's end). Returns its data energy; the targets
// are then its own.
double SkeletonFitter::fitHypothesis(const FitInput& in, const PoseVector& from, double heading_centre,
                                     SkeletonResult& out) {
  PoseProblem& problem = *problem_;
  PoseVector& pose = hypothesis_pose_;
  pose = from;  // assigning reuses the member's storage
  pose[yaw_dof_] = heading_centre;
  problem.heading_centre = heading_centre;
  problem.clamp(pose);
  kept_previous_ = problem.previous;  // assigning reuses the members' storage
  problem.previous = pose;
  minimise(in, pose, std::max(params_.fitting.ccd_max_iter, kHypothesisRounds), out);
  problem.previous = kept_previous_;
  return dataEnergy(in, pose);
}

// The fit as it stands, kept while a hypothesis is tried.
void SkeletonFitter::saveFit(const SkeletonResult& out) {
  kept_targets_ = problem_->targets;  // assigning reuses the members' storage
  kept_evidence_ = evidence_;
  kept_out_energy_ = out.energy;
  kept_heading_centre_ = problem_->heading_centre;
}

void SkeletonFitter::restoreFit(SkeletonResult& out) {
  problem_->targets = kept_targets_;
  evidence_ = kept_evidence_;
  out.energy = kept_out_energy_;
  problem_->heading_centre = kept_heading_centre_;
}

// A person who turned round (or came back in) ends facing the camera with
// the hand labels the wrong way round: each label went with its hand while
// the back was to the camera. The fit then stays turned side-on, one arm
// forward and one back, which explains the swapped hands as well, and no
// local step leads out (synthetic:demo at 1.70 m: hands 52 cm off for the
// last 300 frames). So while the fit is turned, standing, and the toes
// reach toward the camera, the pose is also fitted facing the camera with the
// hand labels exchanged, and the one with clearly less energy stays. The toes
// are what tells front from back here: a back view is a front view mirrored
// with the labels swapped, the same in depth but for the feet (without that
// check, synthetic:turn 8.1 -> 14 cm). Where the toe cue is weak (the
// synthetic person at 1.60 m) nothing is tried. Only a fit that has turned
// (nearly) side-on since it last faced the camera may have turned round: arms
// reaching toward the camera sway the yaw by 30-45 degrees, and the
// hypothesis with the hands exchanged, arms crossed in front, scored lower
// there (synthetic:reach_forward: both hands 30 cm off in frames 125-163).
// A fit with its back to the camera (walking away, or turnOnPastSideOn)
// whose toes reach toward it, standing, may have taken a front view for a
// back view: tried there too.
void SkeletonFitter::tryFacingTheCameraWithHandsSwapped(const FitInput& in, PoseVector& pose, SkeletonResult& out) {
  if (yaw_dof_ < 0 || !state_.turned_round || state_.walk.norm() > kWalkingSpeed) return;
  if (!bothHandsMeasured(in)) return;
  if (!(toeReach(in.segment.points, shin_depths_, foot_depths_) > kToesTowardCamera)) return;

  saveFit(out);
  const double kept_energy = dataEnergy(in, pose);
  swapHandLabels(in);
  if (fitHypothesis(in, pose, 0, out) < kClearlyLowerEnergy * kept_energy) {
    pose = hypothesis_pose_;  // the targets are this pose's (dataEnergy found them)
    swapHandVerdicts(out.verdicts);
    state_.crossing = {};  // the labels now go by their sides
    setHeadingCentre(0);
    return;
  }
  swapHandLabels(in);
  restoreFit(out);
}

// A person turning on the spot goes on past side-on, where the yaw's window
// (facing the camera, or the back to it: updateHeading) stops the fit:
// through synthetic:turn's back view the fit stood side-on at its limit, the
// shoulders 20-33 cm off, and came back round the way it went. So where the
// fit stands at its window's limit, having turned there (kTurningFrames),
// standing and both hands measured, the pose turned on into the other window
// (from its middle: the back view, or facing the camera) is fitted too, and
// the one with clearly less energy stays, the window with it. Not into the
// back view while the toes reach toward the camera: the person faces it.
// Back facing the camera, the fit has followed the turn: the labels are the
// hands' own, so the swapped-hands hypothesis waits for another turn.
void SkeletonFitter::turnOnPastSideOn(const FitInput& in, PoseVector& pose, SkeletonResult& out) {
  if (yaw_dof_ < 0 || state_.walk.norm() > kWalkingSpeed) return;
  const PoseProblem& problem = *problem_;
  const double yaw = pose[yaw_dof_];
  const bool at_max = yaw >= problem.dofMax(yaw_dof_) - kNearYawLimit;
  const bool at_min = yaw <= problem.dofMin(yaw_dof_) + kNearYawLimit;
  if ((!at_max && !at_min) || state_.off_centre_frames < kTurningFrames || !bothHandsMeasured(in)) return;
  const double centre = state_.heading_centre;
  const double other_centre = centre == 0 ? (at_max ? 180.0 : -180.0) : 0.0;
  if (other_centre != 0 && toeReach(in.segment.points, shin_depths_, foot_depths_) > kToesTowardCamera) return;

  saveFit(out);
  const double kept_energy = dataEnergy(in, pose);
  if (fitHypothesis(in, pose, other_centre, out) < kClearlyLowerEnergy * kept_energy) {
    pose = hypothesis_pose_;
    setHeadingCentre(other_centre);
    if (other_centre == 0) state_.turned_round = false;
    return;
  }
  restoreFit(out);
}

bool SkeletonFitter::bothHandsMeasured(const FitInput& in) const {
  const Track* left = trackOf(state_.labels, in.tracks, FeatureRole::LeftHand);
  const Track* right = trackOf(state_.labels, in.tracks, FeatureRole::RightHand);
  return left && right && left->state == TrackState::Measured && right->state == TrackState::Measured;
}

// Both foot labels across the body: given walking in side-on (the lower
// body tells the sides by its own yaw only) or in a crossed stride, they
// stay, as a foot label gives way only to a free foot (lower body at 1.90 m,
// synthetic:still: 24.5 cm, the feet swapped from the entrance on). Where
// the person faces the camera, the fit within kCrossingYaw and the toes
// reaching toward it (the back view is the front view mirrored but for the
// feet), they are exchanged; toeReach runs on such frames only.
void SkeletonFitter::exchangeFeetAcrossTheBody(const FitInput& in, double size, SkeletonResult& out) {
  if (!facingCamera() ||
      !classifier_.feetAcross(roles_, in.features, in.tracks, size, facing(state_.pose), state_.labels))
    return;
  if (!(toeReach(in.segment.points, shin_depths_, foot_depths_) > kToesTowardCamera)) return;
  swapFootLabels(state_.labels);
  swapFootVerdicts(out.verdicts);
}

// A model with a head has its size held by the head; the lower body has
// none, and the size prior held it near the reference body's: a 1.90 m
// person was fitted at 0.96, the torso 17 cm low, a 1.75 m one at 0.95
// (synthetic:still). A standing person's toes lie about
// kFootGeodesicPerHeight of their height from the body's centre along the
// body (the synthetic people, 1.60-1.90 m, two seeds: 0.709-0.719), and the
// geodesic path bends with the leg, so the pose changes it little. So
// without a head the prior is centred on the size the feet's geodesic
// gives, from the 15th frame with both feet measured on (their labels
// settled), at fitting.feet_size_prior (2: it is evidence, not a guess; at
// the reference's 0.3 the seven draws gained nothing, at 3 one flipped).
// The mean starts at the first such frame and takes in 1% per frame after:
// the first frames (walking in) still weigh 87% at the 15th frame and 37%
// at the 100th. The size does not change, and raised arms move the body's
// centre up (at 5% per frame arms_up at 1.60 m went 7.2 -> 8.3 cm); a
// cumulative mean did worse over the seven draws (at weight 1: 8.37
// against 7.99 cm; 1.60 m's demo flipped its feet at its turn, seed 2's
// standing clips 0.4-0.7 cm worse; docs/fitting.md has the table).
void SkeletonFitter::sizeFromFeet(const FitInput& in, PoseProblem& problem) {
  problem.size_centre = 1.0;
  if (head_role_ || params_.fitting.feet_size_prior <= 0) return;
  constexpr double kSmoothing = 0.01;
  constexpr int kFrames = 15;
  const Track* left = trackOf(state_.labels, in.tracks, FeatureRole::LeftFoot);
  const Track* right = trackOf(state_.labels, in.tracks, FeatureRole::RightFoot);
  if (left && right && left->state == TrackState::Measured && right->state == TrackState::Measured) {
    const double geodesic = 0.5 * (left->geodesic + right->geodesic);
    state_.feet_geodesic =
        state_.feet_frames == 0 ? geodesic : (1 - kSmoothing) * state_.feet_geodesic + kSmoothing * geodesic;
    ++state_.feet_frames;
  }
  if (state_.feet_frames >= kFrames) {
    problem.size_centre = state_.feet_geodesic / (kFootGeodesicPerHeight * kReferenceHeight);
    problem.size_prior = params_.fitting.feet_size_prior;
  }
}

void SkeletonFitter::report(const FitInput& in, const PosedJoints& posed, SkeletonResult& out) {
  const auto& joints = model_->joints;
  const auto& targets = problem_->targets;
  const double smoothing = std::clamp(params_.fitting.joint_smoothing, 0.0, 0.95);
  const bool smooth = smoothing > 0 && state_.output.size() == out.joints.size();
  state_.output.resize(out.joints.size());
  int shoulders_tracked = 0;
  int o = 0;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointDef& def = joints[j];
    if (def.hidden) continue;
    SkeletonJoint& sj = out.joints[o];
    Eigen::Vector3f position = posed.position[j].cast<float>();
    if (smooth) position = static_cast<float>(smoothing) * state_.output[o] + static_cast<float>(1 - smoothing) * position;
    state_.output[o] = position;
    sj.position = position;
    const Eigen::Vector2f px = in.camera.project(position);
    sj.pixel = {px.x(), px.y()};
    const JointTarget& t = targets[j];
    // The raw distance, free_behind or not: a shoulder (or the full body's
    // hip) hidden 10 cm or more behind its surface is not seen there, so it
    // is inferred.
    const double d = t.active ? ((t.at_tip ? posed.tip[j] : posed.position[j]) - t.point).norm() : 1.0;
    switch (evidence_[j]) {
      case Evidence::Measured:
        if (def.energy == JointEnergy::Feature || d < kSupportedDistance) {
          sj.state = JointState::Tracked;
          sj.confidence = confidenceFromDistance(d);
        } else {
          sj.state = JointState::Inferred;
          sj.confidence = 0.3f;
        }
        break;
      case Evidence::Extrapolated:
        sj.state = JointState::Inferred;
        sj.confidence = 0.4f;
        break;
      case Evidence::None:
        sj.state = JointState::NotTracked;
        sj.confidence = 0;
        break;
    }
    if (static_cast<int>(j) == shoulder_joints_[0] || static_cast<int>(j) == shoulder_joints_[1])
      shoulders_tracked += sj.state == JointState::Tracked;
    if (def.energy == JointEnergy::Feature) {
      const Track* track = trackOf(state_.labels, in.tracks, def.role);
      sj.track_id = track ? track->id : -1;
    }
    ++o;
  }
  state_.shoulders_tracked = shoulders_tracked == 2;
  for (const auto& [id, role] : state_.labels) out.labels.push_back({id, featureRoleName(role)});
  out.pose.assign(state_.pose.data(), state_.pose.data() + state_.pose.size());  // reuses the storage
  out.size = static_cast<float>(state_.pose[kinematics_->sizeIndex()]);
  out.yaw_window_centre = static_cast<float>(state_.heading_centre);
  if (yaw_dof_ >= 0) out.yaw = static_cast<float>(nearestTurn(state_.pose[yaw_dof_], 0));
  out.fitted = true;
}

}  // namespace opensf
