// The baseline method returns its input as it is, and takes no config.
#include <stdexcept>

#include <gtest/gtest.h>

#include "methods/baseline/baseline_method.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

TEST(Methods, BaselineReturnsTheMeshUnchanged) {
  Mesh m = test::box(0.2, 0.3, 0.4, Eigen::Vector3d(0, 0, 0.2), 2);
  m.UV = m.V.leftCols(2);
  RefineLog log;
  const Mesh out = BaselineMethod().refine(m, MethodConfig{}, &log);
  EXPECT_EQ(out.V, m.V);
  EXPECT_EQ(out.F, m.F);
  EXPECT_EQ(out.UV, m.UV);
  EXPECT_TRUE(log.iterations.empty());
  MethodConfig bad;
  bad.values = {{"iterations", 3}};
  EXPECT_THROW(BaselineMethod().refine(m, bad, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
