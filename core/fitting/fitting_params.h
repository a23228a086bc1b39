#pragma once
#include <string>

#include "core/params/param.h"

namespace opensf {

// The Fitting module: which skeleton, which minimiser, nearest neighbours, CCD.
struct FittingParams {
  std::string skeleton = "upper";
  std::string minimizer = "ccd";
  int nn_depth_step = 3;
  int nn_depth_max_leaf_size = 15;
  int nn_geo_step = 1;
  int nn_geo_max_leaf_size = 15;
  double nn_geo_cutoff_factor = 0.5;
  int ccd_max_iter = 1;
  double ccd_change_thresh = 0.001;
  bool ccd_minimize_size = true;
  double size_prior = 0.3;
  double feet_size_prior = 2.0;
  bool classify_by_motion = false;
  double limb_min_geodesic = 0.35;
  double joint_smoothing = 0.0;
  bool heading_from_walk = true;

  void visit(const ParamVisitor& v) {
    v({.key = "fitting.skeleton", .label = "Skeleton model",
       .doc = "The skeleton fitted inside the user: upper body (9 joints), lower body (8), "
              "full body, simple (5) or a two-bone manipulator.",
       .choices = {"upper", "lower", "full", "simple", "manipulator"}},
      &skeleton);
    v({.key = "fitting.minimizer", .label = "Minimiser",
       .doc = "Energy minimisation: ccd (cyclic coordinate descent on a numerical energy "
              "gradient) or lm (Levenberg-Marquardt).",
       .choices = {"ccd", "lm"}},
      &minimizer);
    v({.key = "fitting.nn_depth_step", .label = "NN depth step", .unit = "px",
       .doc = "Pixels of the depth map skipped when building the body point cloud for nearest "
              "neighbours (every n-th pixel of rows and columns). A user so near the camera that "
              "the cloud would pass 2500 points is sampled more sparsely.",
       .min = 1, .max = 16, .step = 1, .manual = "setNNDepthStep"},
      &nn_depth_step);
    v({.key = "fitting.nn_depth_max_leaf_size", .label = "NN depth max leaf size",
       .doc = "Maximum number of depth points in one leaf of the FLANN KD-tree.",
       .min = 1, .max = 256, .step = 1, .manual = "setNNDepthMaxLeafSize"},
      &nn_depth_max_leaf_size);
    v({.key = "fitting.nn_geo_step", .label = "NN geodesic step", .unit = "px",
       .doc = "Pixels of the geodesic distance map skipped when building its point set for "
              "nearest neighbours.",
       .min = 1, .max = 16, .step = 1, .manual = "setNNGeoStep"},
      &nn_geo_step);
    v({.key = "fitting.nn_geo_max_leaf_size", .label = "NN geodesic max leaf size",
       .doc = "Maximum number of geodesic points in one leaf of the FLANN KD-tree.",
       .min = 1, .max = 256, .step = 1, .manual = "setNNGeoMaxLeafSize"},
      &nn_geo_max_leaf_size);
    v({.key = "fitting.nn_geo_cutoff_factor", .label = "NN geodesic cut-off",
       .doc = "Fraction of the geodesic path from the centre of mass cut off before nearest "
              "neighbours on it are searched (0 keeps the whole path, 1 none of it).",
       .min = 0.0, .max = 1.0, .step = 0.05, .manual = "setNNGeoCutoffFactor"},
      &nn_geo_cutoff_factor);
    v({.key = "fitting.ccd_max_iter", .label = "CCD max iterations",
       .doc = "Rounds of fitting per frame (nearest neighbours re-found, then one minimiser pass "
              "each); more is better and slower. A new fit's first frame gets at least 10.",
       .min = 1, .max = 100, .step = 1, .manual = "setFitCCDMaxIter"},
      &ccd_max_iter);
    v({.key = "fitting.ccd_change_thresh", .label = "CCD change threshold",
       .doc = "CCD sweeps stop, and fitting stops before fitting.ccd_max_iter rounds, when the "
              "energy drops by less than this fraction.",
       .min = 1e-9, .max = 1.0, .log_scale = true, .manual = "setFitCCDChangeThresh"},
      &ccd_change_thresh);
    v({.key = "fitting.ccd_minimize_size", .label = "Optimise skeleton size",
       .doc = "Also optimise the overall size of the skeleton to fit different bodies (scales every "
              "bone). The manipulator never does: it has one end effector to size it by.",
       .manual = "setFitCCDMinimzeSize"},
      &ccd_minimize_size);
    v({.key = "fitting.size_prior", .label = "Size prior",
       .doc = "Pull of the optimised size toward the reference body (1.75 m tall), per squared "
              "size unit: people's sizes scatter about it, and the lower body has nothing above the "
              "pelvis to hold its size up (without a pull it shrinks to the limit, 0.75). "
              "0 leaves the size to the data alone (the lower body's feet: feet size prior).",
       .min = 0.0, .max = 5.0, .step = 0.05},
      &size_prior);
    v({.key = "fitting.feet_size_prior", .label = "Feet size prior",
       .doc = "A model without a head (the lower body), after 15 frames with both feet measured: "
              "pull of the size toward the size the feet's geodesic distance from the centre gives "
              "(a standing person's toes lie about 0.71 of their height from it), per squared size "
              "unit, instead of the size prior's. 0 keeps the size prior throughout.",
       .min = 0.0, .max = 5.0, .step = 0.05},
      &feet_size_prior);
    v({.key = "fitting.classify_by_motion", .label = "Classify hands by motion",
       .doc = "The manual's rule: a hand (or the manipulator's end) is classified only once it has "
              "moved (minSummedRelMeanSpeed). Off: geometry stands in for motion, so a person "
              "standing still is classified too."},
      &classify_by_motion);
    v({.key = "fitting.limb_min_geodesic", .label = "Limb min geodesic distance", .unit = "m",
       .doc = "Without the motion rule, a hand or manipulator end must lie at least this far from "
              "the centre along the body (scaled by the skeleton size).",
       .min = 0.0, .max = 2.0, .step = 0.01},
      &limb_min_geodesic);
    v({.key = "fitting.joint_smoothing", .label = "Joint smoothing",
       .doc = "Temporal smoothing of the reported joints: the weight of last frame's position "
              "(0 reports the raw fit).",
       .min = 0.0, .max = 0.95, .step = 0.05},
      &joint_smoothing);
    v({.key = "fitting.heading_from_walk", .label = "Heading from walking",
       .doc = "A person walking (torso and the body's points both faster than 0.36 m/s across the floor) "
              "is taken to face where "
              "they go: the torso's yaw is drawn toward the direction of travel, and hands are told "
              "left from right across the turned body. Depth alone cannot tell a side-on person's "
              "facing; off, the yaw follows the data only (a person side-stepping while facing the "
              "camera)."},
      &heading_from_walk);
  }
};

// The classificators of the skeleton models: which track is a head, hand, foot.
struct ClassifierParams {
  // SkeletonUpperBody (and Simple, and the upper half of FullBody)
  double head_max_xz_distance = 0.1;
  int head_min_lifetime = 10;
  double head_max_mean_speed = 0.2;
  double hand_torso_height_tolerance = 0.3;
  int hand_min_lifetime = 5;
  double hand_min_summed_rel_mean_speed = 0.05;
  // SkeletonLowerBody
  double foot_torso_height_tolerance = 0.3;
  int foot_min_lifetime = 10;
  // SkeletonManipulator
  double manipulator_torso_height_tolerance = 0.2;
  int manipulator_min_lifetime = 10;
  double manipulator_min_summed_rel_mean_speed = 0.03;
  double manipulator_min_rel_speed = 0.08;

  void visit(const ParamVisitor& v) {
    v({.key = "skeleton.upper_body.head.max_xz_distance", .label = "Head: max XZ distance",
       .unit = "m", .doc = "The head feature must lie within this distance of the torso in the "
                          "XZ plane.",
       .min = 0.0, .max = 1.0, .step = 0.01, .manual = "maxXZDistance"},
      &head_max_xz_distance);
    v({.key = "skeleton.upper_body.head.min_lifetime", .label = "Head: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be the head.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime"},
      &head_min_lifetime);
    v({.key = "skeleton.upper_body.head.max_mean_speed", .label = "Head: max mean speed",
       .unit = "m/frame", .doc = "The head must not move much: its mean speed stays below this.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "maxMeanSpead"},
      &head_max_mean_speed);
    v({.key = "skeleton.upper_body.hand.torso_height_tolerance",
       .label = "Hand: torso height tolerance", .unit = "m",
       .doc = "A hand feature lies above the torso position plus this tolerance.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "torsoHeightTolerance"},
      &hand_torso_height_tolerance);
    v({.key = "skeleton.upper_body.hand.min_lifetime", .label = "Hand: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be a hand.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime"},
      &hand_min_lifetime);
    v({.key = "skeleton.upper_body.hand.min_summed_rel_mean_speed",
       .label = "Hand: min summed mean speed", .unit = "m/frame",
       .doc = "A hand track must have at least this summed relative mean speed (the manual's "
              "motion rule).",
       .min = 0.0, .max = 2.0, .step = 0.005, .manual = "minSummedRelMeanSpeed"},
      &hand_min_summed_rel_mean_speed);
    v({.key = "skeleton.lower_body.foot.torso_height_tolerance",
       .label = "Foot: torso height tolerance", .unit = "m",
       .doc = "A foot feature lies beneath the torso position plus this tolerance.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "torsoHeightTolerance"},
      &foot_torso_height_tolerance);
    v({.key = "skeleton.lower_body.foot.min_lifetime", .label = "Foot: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be a foot.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime"},
      &foot_min_lifetime);
    v({.key = "skeleton.manipulator.torso_height_tolerance",
       .label = "Manipulator: torso height tolerance", .unit = "m",
       .doc = "The end effector lies above the torso position plus this tolerance.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "torsoHeightTolerance"},
      &manipulator_torso_height_tolerance);
    v({.key = "skeleton.manipulator.min_lifetime", .label = "Manipulator: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be the end effector.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime"},
      &manipulator_min_lifetime);
    v({.key = "skeleton.manipulator.min_summed_rel_mean_speed",
       .label = "Manipulator: min summed mean speed", .unit = "m/frame",
       .doc = "The end-effector track must have at least this summed relative mean speed.",
       .min = 0.0, .max = 2.0, .step = 0.005, .manual = "minSummedRelMeanSpeed"},
      &manipulator_min_summed_rel_mean_speed);
    v({.key = "skeleton.manipulator.min_rel_speed", .label = "Manipulator: min speed",
       .unit = "m/frame", .doc = "The end-effector track must move at least this fast now.",
       .min = 0.0, .max = 2.0, .step = 0.005, .manual = "minRelSpeed"},
      &manipulator_min_rel_speed);
  }
};

}  // namespace opensf
