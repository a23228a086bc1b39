#pragma once
#include <string>

#include "core/params/param.h"

namespace opensf {

// The synthetic scene (the embedded default input): who is in it and how the
// simulated Kinect v1 degrades the rendered depth. Every sensor artefact has
// its own switch so a stage can be tested against clean or realistic input.
struct SyntheticParams {
  int seed = 1;
  std::string resolution = "640x480";
  double height = 1.75;
  double build = 1.0;
  bool second_person = false;
  double min_range = 0.5;
  double max_range = 4.5;
  bool quantization = true;
  double noise = 0.07;
  bool shadows = true;
  double edge_noise = 0.5;
  double dropout_rate = 0.002;

  void visit(const ParamVisitor& v) {
    v({.key = "synthetic.seed", .label = "Seed",
       .doc = "Seed of every random artefact; the same seed gives the same frames bit for bit.",
       .min = 0, .max = 1000000, .step = 1},
      &seed);
    v({.key = "synthetic.resolution", .label = "Resolution", .unit = "px",
       .doc = "Depth image size; Kinect v1 intrinsics scaled to it.", .choices = {"640x480", "320x240"}},
      &resolution);
    v({.key = "synthetic.height", .label = "Person height", .unit = "m",
       .doc = "Standing height of the person; every bone length scales with it (human proportions).",
       .min = 1.5, .max = 1.95, .step = 0.01},
      &height);
    v({.key = "synthetic.build", .label = "Build", .unit = "x",
       .doc = "Girth of torso and limbs relative to an average build (bone lengths are unchanged).",
       .min = 0.8, .max = 1.3, .step = 0.05},
      &build);
    v({.key = "synthetic.second_person", .label = "Second person",
       .doc = "A second, shorter person walks across the back of the room (not in the ground truth)."},
      &second_person);
    v({.key = "synthetic.min_range", .label = "Minimum range", .unit = "m",
       .doc = "Nearer surfaces give no reading (0), as on the Kinect v1.", .min = 0.0, .max = 2.0,
       .step = 0.05},
      &min_range);
    v({.key = "synthetic.max_range", .label = "Maximum range", .unit = "m",
       .doc = "Farther surfaces give no reading (0), as on the Kinect v1.", .min = 1.0, .max = 10.0,
       .step = 0.1},
      &max_range);
    v({.key = "synthetic.quantization", .label = "Disparity quantisation",
       .doc = "Quantise disparity to 1/8 px (f = 580 px, baseline 7.5 cm): the depth step grows with "
              "distance squared (about 11 mm at 2 m, 46 mm at 4 m)."},
      &quantization);
    v({.key = "synthetic.noise", .label = "Disparity noise", .unit = "px",
       .doc = "Standard deviation of the Gaussian noise added to the disparity before quantisation "
              "(0 = off); depth noise grows with distance squared.",
       .min = 0.0, .max = 1.0, .step = 0.01},
      &noise);
    v({.key = "synthetic.shadows", .label = "Projector shadows",
       .doc = "No reading where the IR projector (7.5 cm to the camera's right) cannot light the "
              "surface: a band on the left of every depth edge."},
      &shadows);
    v({.key = "synthetic.edge_noise", .label = "Ragged edges",
       .doc = "Probability that a pixel on a depth edge is lost or takes its neighbour's depth "
              "(0 = clean silhouettes).",
       .min = 0.0, .max = 1.0, .step = 0.05},
      &edge_noise);
    v({.key = "synthetic.dropout_rate", .label = "Dropout rate",
       .doc = "Fraction of pixels that randomly give no reading (0 = off).", .min = 0.0, .max = 0.5,
       .step = 0.001, .log_scale = false},
      &dropout_rate);
  }
};

}  // namespace opensf
