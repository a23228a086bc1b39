#pragma once
// Every tunable of the product in one value: each member is the Params struct
// of the stage that owns it. A default-constructed ParamSet holds the
// defaults; ParamTable(paramSet) addresses its fields by key.
#include "core/features/feature_params.h"
#include "core/fitting/fitting_params.h"
#include "core/segmentation/segmentation_params.h"
#include "core/sources/device_params.h"
#include "core/sources/playback_params.h"
#include "core/synthetic/synthetic_params.h"

namespace opensf {

struct ParamSet {
  PlaybackParams playback;
  OpenNIParams openni;
  FreenectParams freenect;
  BackgroundParams background;
  SegmentationParams segmentation;
  GeodesicParams geodesic;
  FeatureParams features;
  TrackingParams tracking;
  FittingParams fitting;
  ClassifierParams classifiers;
  SyntheticParams synthetic;

  void visit(const ParamVisitor& v) {
    playback.visit(v);
    openni.visit(v);
    freenect.visit(v);
    background.visit(v);
    segmentation.visit(v);
    geodesic.visit(v);
    features.visit(v);
    tracking.visit(v);
    fitting.visit(v);
    classifiers.visit(v);
    synthetic.visit(v);
  }
};

}  // namespace opensf
