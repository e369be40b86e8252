// The pull-back's bisection over blends of a result with its input.
#include <vector>

#include <gtest/gtest.h>

#include "methods/atlas3d/pull_back.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

/// A box and a copy of it moved by (1, 0, 0): the blend at alpha is the box moved by alpha.
struct Pair {
  Mesh input = test::box(1, 1, 1, Eigen::Vector3d(0, 0, 0.5), 1);
  Mesh result;
  Pair() {
    result = input;
    result.V.col(0).array() += 1.0;
  }
  /// The alpha a blend of this pair was made with.
  double alpha_of(const Mesh& b) const { return b.V(0, 0) - input.V(0, 0); }
};

TEST(PullBack, ABlendMovesEveryVertexAlongTheLineToTheResult) {
  const Pair p;
  const Mesh b = blend(p.input, p.result, 0.25);
  EXPECT_TRUE(b.V.isApprox(p.input.V + 0.25 * (p.result.V - p.input.V), 0));
  EXPECT_EQ(b.F, p.result.F);
  Mesh other = p.result;
  other.F.row(0).reverseInPlace();
  EXPECT_THROW(blend(p.input, other, 0.5), std::invalid_argument);
  Mesh fewer = p.result;
  fewer.F = p.result.F.topRows(2);
  EXPECT_THROW(blend(p.input, fewer, 0.5), std::invalid_argument);
}

TEST(PullBack, ABlendThatFoldsAFaceFailsUnchecked) {
  // One triangle whose two moving corners pass through its fixed one halfway: both ends face +z,
  // the blend at alpha 0.5 has no area. It is refused without calling the check.
  const Mesh input = test::unit_triangle();
  Mesh result = input;
  result.V << 0, 0, 0, -1, 0, 0, 0, -1, 0;
  EXPECT_FALSE(blend_folds_a_face(input, result, blend(input, result, 0.25)));
  EXPECT_TRUE(blend_folds_a_face(input, result, blend(input, result, 0.5)));
  // A face the result itself turned over (its far corner moved across) is not the blend's fold.
  Mesh turned = input;
  turned.V.row(2) << 0, -1, 0;
  EXPECT_FALSE(blend_folds_a_face(input, turned, blend(input, turned, 0.5)));
  StandCheck given;
  given.passed = true;
  PullBackSettings s;
  s.steps = 1;
  int checked = 0;
  const PullBack pb = pull_back(input, &result, given, s, [&](const Mesh&) {
    ++checked;
    StandCheck c;
    c.passed = true;
    return c;
  });
  EXPECT_EQ(checked, 0);
  EXPECT_EQ(pb.folded, 1);
  EXPECT_EQ(pb.alpha, 1);
}

TEST(PullBack, BisectsToTheSmallestBlendThatPasses) {
  // The check passes alpha >= 0.3: the halvings check 0.5 (pass), 0.25 (fail), 0.375 (pass),
  // 0.3125 (pass), and 0.3125 is returned.
  Pair p;
  std::vector<double> judged;
  StandCheck given;
  given.passed = true;
  given.trd = 0.01;
  PullBackSettings s;
  s.steps = 4;
  const PullBack pb = pull_back(p.input, &p.result, given, s, [&](const Mesh& b) {
    judged.push_back(p.alpha_of(b));
    StandCheck c;
    c.trd = judged.back();
    c.passed = judged.back() >= 0.3;
    return c;
  });
  ASSERT_EQ(judged.size(), 4u);
  EXPECT_DOUBLE_EQ(judged[0], 0.5);
  EXPECT_DOUBLE_EQ(judged[1], 0.25);
  EXPECT_DOUBLE_EQ(judged[2], 0.375);
  EXPECT_DOUBLE_EQ(judged[3], 0.3125);
  EXPECT_EQ(pb.alpha, 0.3125);
  EXPECT_EQ(pb.blends, 4);
  EXPECT_DOUBLE_EQ(pb.check.trd, 0.3125);  // the measurements of the blend returned
  EXPECT_DOUBLE_EQ(p.alpha_of(p.result), 0.3125);
}

TEST(PullBack, WhenNoBlendPassesTheResultIsKept) {
  Pair p;
  const Mesh before = p.result;
  StandCheck given;
  given.passed = true;
  given.trd = 0.01;
  PullBackSettings s;
  s.steps = 3;
  const PullBack pb = pull_back(p.input, &p.result, given, s, [](const Mesh&) { return StandCheck{}; });
  EXPECT_EQ(pb.alpha, 1);
  EXPECT_EQ(pb.blends, 3);
  EXPECT_EQ(pb.check.trd, 0.01);
  EXPECT_EQ(p.result.V, before.V);
  // 0 steps: nothing is judged.
  s.steps = 0;
  const PullBack off = pull_back(p.input, &p.result, given, s, [](const Mesh&) -> StandCheck {
    ADD_FAILURE() << "judged with 0 steps";
    return {};
  });
  EXPECT_EQ(off.blends, 0);
  EXPECT_EQ(off.alpha, 1);
}

}  // namespace
}  // namespace atlas
