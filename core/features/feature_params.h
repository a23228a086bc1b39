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
              "to the body at its 3D-nearest reached pixel, so it gets distances too; not one more "
              "than 0.4 m behind that pixel (another person, merged into the mask where the two "
              "overlap in the image).",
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
  bool protrusions = false;
  double protrusion_window = 0.25;
  double protrusion_margin = 0.08;
  double protrusion_min_geodesic = 0.3;
  double protrusion_merge_radius = 0.15;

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
    v({.key = "features.protrusions", .label = "Protrusions",
       .doc = "Also take the tips of parts clearly in front of the body around them (a hand on the "
              "chest or against the hip, where the geodesic map takes a short cut and has no "
              "extremum) as feature points, where no extremum lies near.",
       },
      &protrusions);
    v({.key = "features.protrusion_window", .label = "Protrusion window", .unit = "m",
       .doc = "Width of the square (at the torso's depth) over which the surface behind a part is "
              "found; parts narrower than this in every direction can be protrusions.",
       .min = 0.05, .max = 1.0, .step = 0.01},
      &protrusion_window);
    v({.key = "features.protrusion_margin", .label = "Protrusion margin", .unit = "m",
       .doc = "A protrusion is at least this much nearer the camera than the surface around it; "
              "lower values take the noise of the depth for bumps.",
       .min = 0.01, .max = 0.5, .step = 0.005},
      &protrusion_margin);
    v({.key = "features.protrusion_min_geodesic", .label = "Protrusion min geodesic", .unit = "m",
       .doc = "A protrusion's tip lies at least this far from the centre along the body (a hand, "
              "not a bump of the chest).",
       .min = 0.0, .max = 2.0, .step = 0.01},
      &protrusion_min_geodesic);
    v({.key = "features.protrusion_merge_radius", .label = "Protrusion merge radius", .unit = "m",
       .doc = "A protrusion's tip with a geodesic extremum within this 3D distance adds no feature "
              "(the extremum is the same hand).",
       .min = 0.0, .max = 1.0, .step = 0.01},
      &protrusion_merge_radius);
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
