// The CLIP model of a build without ONNX Runtime (clip_model_none.cpp, compiled into this test on
// its own): it says it is not built, and every load says how to get it.
#include <gtest/gtest.h>

#include "engine/clip/clip_model.h"

namespace atlas {
namespace {

TEST(ClipNotBuilt, SaysSoAndHowToGetIt) {
  EXPECT_FALSE(clip_runtime_built());
  EXPECT_EQ(clip_runtime_version(), "");
  try {
    ClipModel m({"model.onnx", "", ""}, {});
    FAIL() << "a model loaded without ONNX Runtime";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no ONNX Runtime"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scripts/setup.sh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace atlas
