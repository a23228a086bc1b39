#pragma once
#include "core/params/param.h"

namespace opensf {

// The geodesic distance map (Dijkstra over the user's pixels).
struct GeodesicParams {
  double max_z_dist = 0.1;
  int neighbor_precision = 8;
  int working_width = 160;
  bool bridge_islands = true;

  void visit(const ParamVisitor& v) {
    v({.key = "geodesic.max_z_dist", .label = "Max z distance", .unit = "m",
       .doc = "Graph edges whose 3D length is above this are removed; higher values leave "
              "islands, lower values give wrong distances when arms are in front of the body.",
       .min = 0.005, .max = 1.0, .step = 0.005, .manual = "setGeoMaxZDistThreshold"},
      &max_z_dist);
    v({.key = "geodesic.neighbor_precision", .label = "Neighbours",
       .doc = "Each graph node connects to its 4 (cross) or 8 (full) neighbours; 8 gives a "
              "better map, 4 is faster.",
       .min = 4, .max = 8, .choices = {"4", "8"}, .manual = "setGeoNeighborPrecision"},
      &neighbor_precision);
    v({.key = "geodesic.working_width", .label = "Working width", .unit = "px",
       .doc = "Width of the grid Dijkstra runs on (the input is subsampled by an integer step to "
              "about this width); smaller is faster, coarser.",
       .min = 80, .max = 640, .choices = {"80", "160", "320", "640"}},
      &working_width);
    v({.key = "geodesic.bridge_islands", .label = "Bridge islands",
       .doc = "Join each island (a part cut off by a depth step, e.g. a hand in front of the body) "
              "to the body at its 3D-nearest reached pixel, so it gets distances too.",
       },
      &bridge_islands);
  }
};

// Geodesic iso-patches and their local maxima (the feature points).
struct FeatureParams {
  Size2 iso_patch_resizing{160, 120};
  double iso_patch_width = 0.2;
  double suppress_radius = 0.2;
  int border_margin = 4;

  void visit(const ParamVisitor& v) {
    v({.key = "features.iso_patch_resizing", .label = "Iso-patch resizing", .unit = "px",
       .doc = "The distance map is resized to this size before cutting it into iso-patches, "
              "to reduce noise and time.",
       .min = 16, .max = 640, .step = 8, .manual = "setIsoPatchResizing"},
      &iso_patch_resizing);
    v({.key = "features.iso_patch_width", .label = "Iso-patch width", .unit = "m",
       .doc = "Geodesic distance range within one iso-patch; higher values give fewer, bigger "
              "patches, lower values more local maxima.",
       .min = 0.02, .max = 1.0, .step = 0.01, .manual = "setIsoPatchWidth"},
      &iso_patch_width);
    v({.key = "features.suppress_radius", .label = "Suppression radius", .unit = "m",
       .doc = "A feature with another one within this 3D distance and this geodesic distance "
              "that lies farther from the centre is dropped.",
       .min = 0.0, .max = 1.0, .step = 0.01},
      &suppress_radius);
    v({.key = "features.border_margin", .label = "Border margin", .unit = "px",
       .doc = "Features this close to the image border are dropped: there the view cuts the "
              "silhouette, the body does not end (0 = keep them).",
       .min = 0, .max = 50, .step = 1},
      &border_margin);
  }
};

// Tracking the feature points over time (assignment, Kalman, temporal stats).
struct TrackingParams {
  double search_radius = 0.3;
  int lifespan = 10;
  int temp_timespan = 20;
  double kf_measurement_noise = 1e-5;
  double kf_process_noise = 1e-6;

  void visit(const ParamVisitor& v) {
    v({.key = "tracking.search_radius", .label = "Search radius", .unit = "m",
       .doc = "A feature can only continue a track of the previous frame within this radius; "
              "higher values risk mismatches, lower values limit the speed.",
       .min = 0.01, .max = 2.0, .step = 0.01, .manual = "setTrSearchRadius"},
      &search_radius);
    v({.key = "tracking.lifespan", .label = "Lifespan", .unit = "frames",
       .doc = "A lost track is extrapolated and may be reassigned for this many frames, then "
              "removed.",
       .min = 0, .max = 300, .step = 1, .manual = "setTrFtLifespan"},
      &lifespan);
    v({.key = "tracking.temp_timespan", .label = "Temporal timespan", .unit = "frames",
       .doc = "Number of frames over which the cumulative (summed) temporal values of a track "
              "are computed.",
       .min = 1, .max = 300, .step = 1, .manual = "setTrFtPointTempTimespan"},
      &temp_timespan);
    v({.key = "tracking.kf_measurement_noise", .label = "Kalman measurement noise",
       .doc = "Measurement noise of the Kalman filter on track positions; higher values smooth "
              "more.",
       .min = 1e-9, .max = 1.0, .log_scale = true, .manual = "setTrFtKfMeasurementNoise"},
      &kf_measurement_noise);
    v({.key = "tracking.kf_process_noise", .label = "Kalman process noise",
       .doc = "Process noise of the Kalman filter on track positions; smaller values smooth more.",
       .min = 1e-9, .max = 1.0, .log_scale = true, .manual = "setTrFtKfProcessNoise"},
      &kf_process_noise);
  }
};

}  // namespace opensf
