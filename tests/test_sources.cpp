#include <gtest/gtest.h>

#include "core/sources/source_factory.h"
#include "core/util/error.h"
#include "tests/test_support.h"

namespace opensf {
namespace {

std::string openError(const std::string& name) {
  try {
    openSource(name);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(SourceFactory, UnknownNamesGiveOneClearMessage) {
  const std::string missing = openError("/no/such/recording");
  EXPECT_NE(missing.find("/no/such/recording"), std::string::npos) << missing;
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  EXPECT_NE(openError("").find("no source"), std::string::npos);
}

TEST(SourceFactory, OpensAFolderAsARecording) {
  OPENSF_REQUIRE_REAL_DATA(dir, "skeltrack");
  const auto source = openSource(dir.string());
  EXPECT_EQ(source->info().kind, "recording");
  EXPECT_TRUE(source->seekable());
}

}  // namespace
}  // namespace opensf
