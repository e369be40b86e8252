// The method registry names every method and refuses an unknown one, listing the known.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "harness/run/method_registry.h"

namespace atlas {
namespace {

TEST(Methods, RegistryKnowsBaselineAndAtlas3d) {
  EXPECT_EQ(make_method("baseline")->name(), "baseline");
  EXPECT_EQ(make_method("atlas3d")->name(), "atlas3d");
  try {
    make_method("nonsense");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("atlas3d"), std::string::npos);
  }
}

TEST(Methods, RegistryKnowsTheBaselines) {
  EXPECT_EQ(make_method("cut-plane")->name(), "cut-plane");
  EXPECT_EQ(make_method("make-it-stand")->name(), "make-it-stand");
}

}  // namespace
}  // namespace atlas
