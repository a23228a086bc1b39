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

  void visit(const ParamVisitor& v) {
    v({.key = "fitting.skeleton", .label = "Skeleton model",
       .doc = "The skeleton fitted inside the user: upper body (9 joints), lower body (8), "
              "full body, simple (5) or a two-bone manipulator.",
       .choices = {"upper", "lower", "full", "simple", "manipulator"}, .implemented = false},
      &skeleton);
    v({.key = "fitting.minimizer", .label = "Minimiser",
       .doc = "Energy minimisation: ccd (cyclic coordinate descent on a numerical energy "
              "gradient) or lm (Levenberg-Marquardt).",
       .choices = {"ccd", "lm"}, .implemented = false},
      &minimizer);
    v({.key = "fitting.nn_depth_step", .label = "NN depth step", .unit = "px",
       .doc = "Pixels of the depth map skipped when building the body point cloud for nearest "
              "neighbours.",
       .min = 1, .max = 16, .step = 1, .manual = "setNNDepthStep", .implemented = false},
      &nn_depth_step);
    v({.key = "fitting.nn_depth_max_leaf_size", .label = "NN depth max leaf size",
       .doc = "Maximum number of depth points in one leaf of the FLANN KD-tree.",
       .min = 1, .max = 256, .step = 1, .manual = "setNNDepthMaxLeafSize", .implemented = false},
      &nn_depth_max_leaf_size);
    v({.key = "fitting.nn_geo_step", .label = "NN geodesic step", .unit = "px",
       .doc = "Pixels of the geodesic distance map skipped when building its point set for "
              "nearest neighbours.",
       .min = 1, .max = 16, .step = 1, .manual = "setNNGeoStep", .implemented = false},
      &nn_geo_step);
    v({.key = "fitting.nn_geo_max_leaf_size", .label = "NN geodesic max leaf size",
       .doc = "Maximum number of geodesic points in one leaf of the FLANN KD-tree.",
       .min = 1, .max = 256, .step = 1, .manual = "setNNGeoMaxLeafSize", .implemented = false},
      &nn_geo_max_leaf_size);
    v({.key = "fitting.nn_geo_cutoff_factor", .label = "NN geodesic cut-off",
       .doc = "Fraction of the geodesic path from the centre of mass cut off before nearest "
              "neighbours on it are searched (0 keeps the whole path, 1 none of it).",
       .min = 0.0, .max = 1.0, .step = 0.05, .manual = "setNNGeoCutoffFactor",
       .implemented = false},
      &nn_geo_cutoff_factor);
    v({.key = "fitting.ccd_max_iter", .label = "CCD max iterations",
       .doc = "Maximum iterations of the CCD inverse kinematics per frame; more is better and "
              "slower.",
       .min = 1, .max = 100, .step = 1, .manual = "setFitCCDMaxIter", .implemented = false},
      &ccd_max_iter);
    v({.key = "fitting.ccd_change_thresh", .label = "CCD change threshold",
       .doc = "CCD stops early when the energy changes by less than this.",
       .min = 1e-9, .max = 1.0, .log_scale = true, .manual = "setFitCCDChangeThresh",
       .implemented = false},
      &ccd_change_thresh);
    v({.key = "fitting.ccd_minimize_size", .label = "Optimise skeleton size",
       .doc = "Also optimise the overall size of the skeleton to fit different bodies.",
       .manual = "setFitCCDMinimzeSize", .implemented = false},
      &ccd_minimize_size);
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
       .min = 0.0, .max = 1.0, .step = 0.01, .manual = "maxXZDistance", .implemented = false},
      &head_max_xz_distance);
    v({.key = "skeleton.upper_body.head.min_lifetime", .label = "Head: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be the head.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime", .implemented = false},
      &head_min_lifetime);
    v({.key = "skeleton.upper_body.head.max_mean_speed", .label = "Head: max mean speed",
       .unit = "m/frame", .doc = "The head must not move much: its mean speed stays below this.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "maxMeanSpead", .implemented = false},
      &head_max_mean_speed);
    v({.key = "skeleton.upper_body.hand.torso_height_tolerance",
       .label = "Hand: torso height tolerance", .unit = "m",
       .doc = "A hand feature lies above the torso position plus this tolerance.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "torsoHeightTolerance",
       .implemented = false},
      &hand_torso_height_tolerance);
    v({.key = "skeleton.upper_body.hand.min_lifetime", .label = "Hand: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be a hand.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime", .implemented = false},
      &hand_min_lifetime);
    v({.key = "skeleton.upper_body.hand.min_summed_rel_mean_speed",
       .label = "Hand: min summed mean speed", .unit = "m/frame",
       .doc = "A hand track must have at least this summed relative mean speed (the manual's "
              "motion rule).",
       .min = 0.0, .max = 2.0, .step = 0.005, .manual = "minSummedRelMeanSpeed",
       .implemented = false},
      &hand_min_summed_rel_mean_speed);
    v({.key = "skeleton.lower_body.foot.torso_height_tolerance",
       .label = "Foot: torso height tolerance", .unit = "m",
       .doc = "A foot feature lies beneath the torso position plus this tolerance.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "torsoHeightTolerance",
       .implemented = false},
      &foot_torso_height_tolerance);
    v({.key = "skeleton.lower_body.foot.min_lifetime", .label = "Foot: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be a foot.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime", .implemented = false},
      &foot_min_lifetime);
    v({.key = "skeleton.manipulator.torso_height_tolerance",
       .label = "Manipulator: torso height tolerance", .unit = "m",
       .doc = "The end effector lies above the torso position plus this tolerance.",
       .min = 0.0, .max = 2.0, .step = 0.01, .manual = "torsoHeightTolerance",
       .implemented = false},
      &manipulator_torso_height_tolerance);
    v({.key = "skeleton.manipulator.min_lifetime", .label = "Manipulator: min lifetime",
       .unit = "frames", .doc = "A track must be this old before it can be the end effector.",
       .min = 0, .max = 300, .step = 1, .manual = "minLifetime", .implemented = false},
      &manipulator_min_lifetime);
    v({.key = "skeleton.manipulator.min_summed_rel_mean_speed",
       .label = "Manipulator: min summed mean speed", .unit = "m/frame",
       .doc = "The end-effector track must have at least this summed relative mean speed.",
       .min = 0.0, .max = 2.0, .step = 0.005, .manual = "minSummedRelMeanSpeed",
       .implemented = false},
      &manipulator_min_summed_rel_mean_speed);
    v({.key = "skeleton.manipulator.min_rel_speed", .label = "Manipulator: min speed",
       .unit = "m/frame", .doc = "The end-effector track must move at least this fast now.",
       .min = 0.0, .max = 2.0, .step = 0.005, .manual = "minRelSpeed", .implemented = false},
      &manipulator_min_rel_speed);
  }
};

}  // namespace opensf
