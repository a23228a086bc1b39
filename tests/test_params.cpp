// The registry against the manual's table: every parameter the 2012 manual
// names is present with its default, and the registry's own rules hold.
#include <map>
#include <optional>
#include <set>

#include <gtest/gtest.h>

#include "core/params/param_table.h"
#include "core/pipeline/param_set.h"
#include "core/util/error.h"

namespace opensf {
namespace {

struct ManualEntry {
  const char* key;
  const char* manual;
  std::optional<ParamValue> value;  // empty where the manual prints no default
};

// From ../shared/spec/OpenSF-manual.txt (defaults as printed there).
const std::vector<ManualEntry> kManualTable = {
    {"segmentation.threshold", "setThreshold", 0.15},
    {"segmentation.eroding_size", "setErodingSize", 3},
    {"segmentation.median_blur_size", "setMedianBlurSize", 3},
    {"segmentation.contours_factor", "setContoursFactor", 300},
    {"geodesic.max_z_dist", "setGeoMaxZDistThreshold", 0.1},
    {"geodesic.neighbor_precision", "setGeoNeighborPrecision", 8},
    {"features.iso_patch_resizing", "setIsoPatchResizing", Size2{160, 120}},
    {"features.iso_patch_width", "setIsoPatchWidth", 0.2},
    {"tracking.search_radius", "setTrSearchRadius", 0.3},
    {"tracking.lifespan", "setTrFtLifespan", 10},
    {"tracking.temp_timespan", "setTrFtPointTempTimespan", 20},
    {"tracking.kf_measurement_noise", "setTrFtKfMeasurementNoise", 1e-5},
    {"tracking.kf_process_noise", "setTrFtKfProcessNoise", 1e-6},
    {"fitting.nn_depth_step", "setNNDepthStep", 3},
    {"fitting.nn_depth_max_leaf_size", "setNNDepthMaxLeafSize", 15},
    {"fitting.nn_geo_step", "setNNGeoStep", 1},
    {"fitting.nn_geo_max_leaf_size", "setNNGeoMaxLeafSize", 15},
    {"fitting.nn_geo_cutoff_factor", "setNNGeoCutoffFactor", 0.5},
    {"fitting.ccd_max_iter", "setFitCCDMaxIter", 1},
    {"fitting.ccd_change_thresh", "setFitCCDChangeThresh", 0.001},
    {"fitting.ccd_minimize_size", "setFitCCDMinimzeSize", true},
    {"skeleton.upper_body.head.max_xz_distance", "maxXZDistance", 0.1},
    {"skeleton.upper_body.head.min_lifetime", "minLifetime", 10},
    {"skeleton.upper_body.head.max_mean_speed", "maxMeanSpead", 0.2},
    {"skeleton.upper_body.hand.torso_height_tolerance", "torsoHeightTolerance", 0.3},
    {"skeleton.upper_body.hand.min_lifetime", "minLifetime", 5},
    {"skeleton.upper_body.hand.min_summed_rel_mean_speed", "minSummedRelMeanSpeed", 0.05},
    {"skeleton.lower_body.foot.torso_height_tolerance", "torsoHeightTolerance", 0.3},
    {"skeleton.lower_body.foot.min_lifetime", "minLifetime", 10},
    {"skeleton.manipulator.torso_height_tolerance", "torsoHeightTolerance", 0.2},
    {"skeleton.manipulator.min_lifetime", "minLifetime", 10},
    {"skeleton.manipulator.min_summed_rel_mean_speed", "minSummedRelMeanSpeed", 0.03},
    {"skeleton.manipulator.min_rel_speed", "minRelSpeed", 0.08},
    {"playback.speed", "setPlaybackSpeed", 1.0},
    {"playback.repeat", "setRepeat", false},
    {"playback.pause", "setPauseMode", false},
    // Input setters the manual names without a default.
    {"freenect.tilt_degrees", "setMotorAngle", std::nullopt},
    {"openni.register_depth", "setRegisterDepth", std::nullopt},
};

TEST(Registry, HoldsEveryManualParameterWithItsDefault) {
  ParamSet defaults;
  const ParamTable table(defaults);
  for (const auto& m : kManualTable) {
    SCOPED_TRACE(m.key);
    const ParamEntry* e = table.find(m.key);
    ASSERT_NE(e, nullptr) << "missing from the registry";
    EXPECT_EQ(e->spec.manual, m.manual);
    if (m.value) {
      EXPECT_EQ(readRef(e->ref), *m.value);
    }
  }
}

TEST(Registry, EveryManualSetterIsAccountedFor) {
  // A manual setter in the registry that the table above does not list would
  // mean the table (and so this test) has fallen behind the registry.
  ParamSet defaults;
  const ParamTable table(defaults);
  std::set<std::string> listed;
  for (const auto& m : kManualTable) listed.insert(m.key);
  for (const auto& e : table.entries())
    if (!e.spec.manual.empty() && e.spec.manual != "BackgroundFirst") {
      EXPECT_TRUE(listed.count(e.spec.key)) << e.spec.key << " names manual setter " << e.spec.manual;
    }
}

TEST(Registry, EverySpecIsComplete) {
  ParamSet defaults;
  const ParamTable table(defaults);
  ASSERT_GE(table.entries().size(), kManualTable.size());
  for (const auto& e : table.entries()) {
    SCOPED_TRACE(e.spec.key);
    const auto& s = e.spec;
    EXPECT_FALSE(s.label.empty());
    EXPECT_FALSE(s.doc.empty());
    EXPECT_FALSE(s.group.empty());
    EXPECT_NE(s.key.find('.'), std::string::npos);
    for (char c : s.key) EXPECT_TRUE(std::islower(c) || std::isdigit(c) || c == '_' || c == '.') << c;
    if (s.type == ParamType::Float || s.type == ParamType::Int || s.type == ParamType::Size) {
      EXPECT_LT(s.min, s.max);
    }
    if (s.type == ParamType::Enum) {
      EXPECT_FALSE(s.choices.empty());
    }
    // The default itself must pass the checks every other value passes.
    EXPECT_NO_THROW(checkParamValue(s, readRef(e.ref)));
  }
}

TEST(Registry, SetChecksTypeRangeAndChoices) {
  ParamSet p;
  ParamTable table(p);
  table.set("segmentation.threshold", 0.3);
  EXPECT_DOUBLE_EQ(p.segmentation.threshold, 0.3);
  table.set("segmentation.threshold", 1);  // an int is a fine float
  EXPECT_DOUBLE_EQ(p.segmentation.threshold, 1.0);
  EXPECT_THROW(table.set("segmentation.threshold", 5.0), Error);
  EXPECT_THROW(table.set("segmentation.threshold", std::string("x")), Error);
  EXPECT_THROW(table.set("geodesic.neighbor_precision", 6), Error);
  table.set("geodesic.neighbor_precision", 4);
  EXPECT_EQ(p.geodesic.neighbor_precision, 4);
  EXPECT_THROW(table.set("fitting.skeleton", std::string("octopus")), Error);
  EXPECT_THROW(table.set("no.such_key", 1), Error);
  EXPECT_DOUBLE_EQ(p.segmentation.threshold, 1.0) << "a refused value changes nothing";
}

TEST(Registry, SetFromTextParsesEachType) {
  ParamSet p;
  ParamTable table(p);
  table.setFromText("segmentation.threshold=0.25");
  table.setFromText(" tracking.lifespan = 12 ");
  table.setFromText("fitting.ccd_minimize_size=false");
  table.setFromText("features.iso_patch_resizing=80x60");
  table.setFromText("fitting.skeleton=full");
  EXPECT_DOUBLE_EQ(p.segmentation.threshold, 0.25);
  EXPECT_EQ(p.tracking.lifespan, 12);
  EXPECT_FALSE(p.fitting.ccd_minimize_size);
  EXPECT_EQ(p.features.iso_patch_resizing, (Size2{80, 60}));
  EXPECT_EQ(p.fitting.skeleton, "full");
  for (const char* bad : {"segmentation.threshold", "segmentation.threshold=", "segmentation.threshold=abc",
                          "tracking.lifespan=1.5", "features.iso_patch_resizing=80", "fitting.ccd_minimize_size=maybe",
                          "=3", "segmentation.threshold=nan", "segmentation.threshold=inf"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(table.setFromText(bad), Error);
  }
}

TEST(Registry, ErrorsNameTheKey) {
  ParamSet p;
  ParamTable table(p);
  try {
    table.setFromText("segmentation.eroding_size=99");
    FAIL() << "accepted an out-of-range value";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("segmentation.eroding_size"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace opensf
