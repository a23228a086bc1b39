#pragma once
// The Fitting module: a skeleton model fitted inside the tracked user each
// frame. Tracks are classified (head, hands, feet), every joint gets its
// energy's target (end effectors their feature or an extrapolator's point,
// inner joints nearest neighbours on the geodesic path or the body cloud),
// and the chosen minimiser moves the pose from last frame's toward them;
// fitting.ccd_max_iter rounds re-find the nearest neighbours in between.
// All temporal state is one copyable value (save/restore for stepping back).
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/intrinsics.h"
#include "core/features/feature_detector.h"
#include "core/features/feature_tracker.h"
#include "core/features/geodesic_map.h"
#include "core/fitting/fitting_params.h"
#include "core/fitting/hand_crossing.h"
#include "core/fitting/nearest_body_points.h"
#include "core/fitting/pose_problem.h"
#include "core/fitting/skeleton_model.h"
#include "core/fitting/skeleton_result.h"
#include "core/fitting/track_classifier.h"
#include "core/segmentation/segmenter.h"

namespace opensf {

struct FitterState {
  const SkeletonModel* model = nullptr;  // the model it was fitted with
  bool engaged = false;
  int user_id = 0;        // the segment's user the skeleton belongs to
  PoseVector pose;        // last frame's fitted pose
  TrackLabels labels;
  // The end effectors labelled at least once since the skeleton started (bit
  // per FeatureRole): only a hand seen before is extrapolated.
  unsigned seen_roles = 0;
  std::vector<Eigen::Vector3f> output;  // last frame's reported joints (smoothing)
  // The torso's walking velocity on the floor (x, z; metres per frame,
  // smoothed): a walking person faces where they go.
  bool has_torso = false;
  Eigen::Vector3f torso{0, 0, 0};
  Eigen::Vector2f walk{0, 0};
  // The centre of the root yaw's half turn: 0 facing the camera, +-180 with
  // the back to it: set by walking away or by turning on past side-on
  // (turnOnPastSideOn), cleared by walking toward the camera or across, by
  // turning on again, or by the swapped-hands hypothesis winning.
  double heading_centre = 0;
  // The body's motion (the mean of the user's points): on the floor (x, z)
  // and in height, metres per frame, smoothed; frames walking away in a row.
  bool has_body = false;
  Eigen::Vector3f body{0, 0, 0};
  Eigen::Vector2f body_walk{0, 0};
  float body_rise = 0;
  int away_frames = 0;
  bool turned_round = false;  // turned kTurnedRoundYaw since it last faced the camera
  int off_centre_frames = 0;  // frames in a row the fit stood kTurningYaw or more off its yaw window's centre
  HandCrossingState crossing;  // hands crossed in front of the body
  // Both shoulders were reported tracked (their targets within
  // kSupportedDistance) on the last frame: their bumps can be told from hands.
  bool shoulders_tracked = false;
  // The feet's geodesic distance from the body's centre (metres, a slow
  // running mean over the frames with both feet measured) and how many such
  // frames: a model without a head takes its size from it
  // (SkeletonFitter::sizeFromFeet).
  double feet_geodesic = 0;
  int feet_frames = 0;
};

struct FitInput {
  const cv::Mat1w& depth;
  const UserSegment& segment;
  const GeodesicMap& geodesic;
  const FeatureSet& features;
  const std::vector<Track>& tracks;
  const CameraIntrinsics& camera;
};

class SkeletonFitter {
 public:
  struct Params {
    FittingParams fitting;
    ClassifierParams classifiers;
  };
  // The first frame of a fit starts from the rest pose and gets at least
  // this many rounds to settle.
  static constexpr int kFirstFrameRounds = 10;
  // CCD sweeps within one round, at most (each sweep: every chain once).
  static constexpr int kMaxCcdSweeps = 12;
  // The torso point and the mean of the user's points both walking faster
  // than this (metres per frame, 0.36 m/s at 30 fps) turn the torso toward
  // the direction of travel (fitting.heading_from_walk).
  static constexpr double kWalkingSpeed = 0.012;
  // The root yaw's window turns round (the back to the camera) when the
  // body walks within kWalkingAway degrees of straight away from the camera
  // for kAwayFrames frames in a row while the fit is turned at least
  // kTurnedAway degrees; it turns back when the body walks more than
  // kWalkingNotAway degrees off straight away (toward the camera or across).
  // A body whose height changes by more than kWalkingRise of its speed is
  // not walking (a squat).
  static constexpr double kWalkingAway = 60;
  static constexpr double kWalkingNotAway = 75;
  static constexpr int kAwayFrames = 8;
  static constexpr double kTurnedAway = 70;
  static constexpr double kWalkingRise = 0.5;
  // The hypothesis facing the camera with the hand labels exchanged is tried,
  // standing with both hands measured, when the fit is turned at least
  // kTurnedYaw (degrees), has turned at least kTurnedRoundYaw since it last
  // faced the camera (within kTurnedYaw), and the toes reach this far toward
  // the camera (metres; turnOnPastSideOn does not turn into the back view
  // then). A hypothesis (that one, or turned on past side-on) stays when its
  // data energy is below this share of the fit's; it gets at least this
  // many rounds.
  static constexpr double kTurnedYaw = 20;
  static constexpr double kTurnedRoundYaw = 70;
  static constexpr double kToesTowardCamera = 0.055;
  static constexpr double kClearlyLowerEnergy = 0.8;
  static constexpr int kHypothesisRounds = 3;
  // The fit may turn on past side-on when its yaw stands within this many
  // degrees of its window's limit, having stood kTurningYaw or more off the
  // window's centre for kTurningFrames frames in a row: a turn, not a jump (a
  // deep squat threw the yaw 60 degrees in 3 frames, synthetic:squat at seed 3).
  static constexpr double kNearYawLimit = 2;
  static constexpr double kTurningYaw = 45;
  static constexpr int kTurningFrames = 10;
  // The fit faces the camera within this many degrees (facingCamera()):
  // hands are followed through a crossing (hand_crossing.h), the shoulders
  // refuse their bumps as hands, and a protrusion's tip may be a hand.
  static constexpr double kCrossingYaw = 45;
  // A lost hand is extrapolated only where body points lie within this
  // distance of it (metres, reference size).
  static constexpr double kHandReach = 0.2;
  // A standing person's foot (its toes) lies this fraction of their height
  // from the body's centre along the body (sizeFromFeet).
  static constexpr double kFootGeodesicPerHeight = 0.713;

  SkeletonFitter() { setParams({}); }
  explicit SkeletonFitter(const Params& params) { setParams(params); }
  // Throws Error naming fitting.skeleton or fitting.minimizer when unknown.
  void setParams(const Params& params);
  const SkeletonModel& model() const { return *model_; }
  void reset() { state_ = {}; }

  void process(const FitInput& in, SkeletonResult& out);

  FitterState saveState() const { return state_; }
  void restoreState(const FitterState& state) { state_ = state; }

 private:
  enum class Evidence { None, Extrapolated, Measured };
  void computeTargets(const FitInput& in, const PosedJoints& posed, double size);
  void minimise(const FitInput& in, PoseVector& pose, int rounds, SkeletonResult& out);
  double dataEnergy(const FitInput& in, const PoseVector& pose);
  // The geodesic path of `role`'s labelled track, for its joint's neighbours.
  void buildPath(const FitInput& in, FeatureRole role);
  // The hand labels exchanged, their paths with them (the turn-round hypothesis).
  void swapHandLabels(const FitInput& in);
  void exchangeFeetAcrossTheBody(const FitInput& in, double size, SkeletonResult& out);
  void sizeFromFeet(const FitInput& in, PoseProblem& problem);
  void followCrossedHands(const FitInput& in, SkeletonResult& out);
  void tryFacingTheCameraWithHandsSwapped(const FitInput& in, PoseVector& pose, SkeletonResult& out);
  void turnOnPastSideOn(const FitInput& in, PoseVector& pose, SkeletonResult& out);
  // Another hypothesis of the pose, in hypothesis_pose_: fitHypothesis fits
  // it; saveFit and restoreFit keep and put back the fit it competes with.
  double fitHypothesis(const FitInput& in, const PoseVector& from, double heading_centre, SkeletonResult& out);
  void saveFit(const SkeletonResult& out);
  void restoreFit(SkeletonResult& out);
  void setHeadingCentre(double centre);
  bool bothHandsMeasured(const FitInput& in) const;
  void report(const FitInput& in, const PosedJoints& posed, SkeletonResult& out);
  int pathSlot(FeatureRole role) const { return static_cast<int>(role); }
  void updateWalk(const FeatureSet& features, const std::optional<Eigen::Vector3f>& body);
  void updateHeading(PoseProblem& problem);
  Eigen::Vector3d facing(const PoseVector& pose) const;
  // The fit (last frame's pose) faces the camera within kCrossingYaw; a
  // model without a yaw always does.
  bool facingCamera() const;

  Params params_;
  const SkeletonModel* model_ = nullptr;
  std::unique_ptr<SkeletonKinematics> kinematics_;
  std::unique_ptr<PoseProblem> problem_;
  std::vector<FeatureRole> roles_;             // the model's end effectors
  bool head_role_ = false;                     // one of them is the head
  int yaw_dof_ = -1;                           // the root's yaw
  std::array<int, 2> shoulder_joints_{-1, -1};  // left, right; -1: the model has none
  std::vector<SkeletonJoint> unfitted_joints_;  // the model's output joints, not yet placed
  TrackClassifier classifier_;
  NearestBodyPoints nearest_;
  std::vector<Evidence> evidence_;  // per joint, this round
  PosedJoints posed_;
  std::vector<float> shin_depths_, foot_depths_;  // toeReach's scratch
  std::vector<JointTarget> kept_targets_;          // the fit kept while another hypothesis is tried
  std::vector<Evidence> kept_evidence_;
  float kept_out_energy_ = 0;
  double kept_heading_centre_ = 0;
  PoseVector kept_previous_;
  PoseVector hypothesis_pose_;
  FitterState state_;
};

}  // namespace opensf
