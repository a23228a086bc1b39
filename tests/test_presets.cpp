#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/params/param_table.h"
#include "core/params/preset.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

std::string loadError(const std::filesystem::path& file, ParamSet& params) {
  try {
    loadPreset(file, params);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(Preset, RoundTripKeepsEveryChangedValue) {
  test::TempDir dir;
  ParamSet changed;
  ParamTable table(changed);
  table.setFromText("segmentation.threshold=0.25");
  table.setFromText("geodesic.neighbor_precision=4");
  table.setFromText("features.iso_patch_resizing=80x60");
  table.setFromText("fitting.ccd_minimize_size=false");
  table.setFromText("fitting.skeleton=full");
  savePreset(dir / "p.json", changed);

  ParamSet loaded;
  loadPreset(dir / "p.json", loaded);
  const ParamTable a(changed), b(loaded);
  for (const auto& e : a.entries()) EXPECT_EQ(readRef(e.ref), b.get(e.spec.key)) << e.spec.key;
}

TEST(Preset, SavesOnlyValuesThatDifferFromDefaults) {
  ParamSet p;
  EXPECT_TRUE(presetToJson(p)["params"].empty());
  p.segmentation.threshold = 0.2;
  const auto j = presetToJson(p);
  ASSERT_EQ(j["params"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["params"]["segmentation.threshold"].get<double>(), 0.2);
}

TEST(Preset, BadFileNamesEveryProblemAndAppliesNothing) {
  test::TempDir dir;
  writeText(dir / "bad.json", R"({"format": "opensf-preset", "version": 1, "params": {
      "segmentation.threshold": 0.3,
      "segmentation.no_such": 1,
      "tracking.lifespan": "ten",
      "geodesic.max_z_dist": 99.0}})");
  ParamSet p;
  const std::string message = loadError(dir / "bad.json", p);
  EXPECT_NE(message.find("segmentation.no_such"), std::string::npos) << message;
  EXPECT_NE(message.find("tracking.lifespan"), std::string::npos) << message;
  EXPECT_NE(message.find("geodesic.max_z_dist"), std::string::npos) << message;
  EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
  EXPECT_DOUBLE_EQ(p.segmentation.threshold, 0.15) << "a valid entry of a bad file is not applied";
}

TEST(Preset, EachMalformedFileGivesAClearError) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json {", "not valid JSON"},
      {"[1, 2]", "JSON object"},
      {R"({"format": "something-else", "params": {}})", "format"},
      {R"({"format": "opensf-preset", "version": 99, "params": {}})", "version"},
      {R"({"format": "opensf-preset"})", "params"},
      {R"({"params": {"tracking.lifespan": 2.5}})", "whole number"},
      {R"({"params": {"fitting.ccd_minimize_size": 1}})", "true or false"},
      {R"({"params": {"features.iso_patch_resizing": [160]}})", "size"},
      {R"({"params": {"fitting.skeleton": "octopus"}})", "octopus"},
  };
  for (const auto& [text, expected] : cases) {
    SCOPED_TRACE(text);
    writeText(dir / "p.json", text);
    ParamSet p;
    const std::string message = loadError(dir / "p.json", p);
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  ParamSet p;
  EXPECT_NE(loadError(dir / "missing.json", p).find("does not exist"), std::string::npos);
}

TEST(Preset, AcceptsSizeAsArrayOrText) {
  ParamSet p;
  applyPreset(nlohmann::json::parse(R"({"params": {"features.iso_patch_resizing": [80, 60]}})"), p, "t");
  EXPECT_EQ(p.features.iso_patch_resizing, (Size2{80, 60}));
  applyPreset(nlohmann::json::parse(R"({"params": {"features.iso_patch_resizing": "320x240"}})"), p, "t");
  EXPECT_EQ(p.features.iso_patch_resizing, (Size2{320, 240}));
}

}  // namespace
}  // namespace opensf
