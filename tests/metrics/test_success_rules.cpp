// The success rule's readings (metrics/perturbation_success): a wide, low box that rights itself
// succeeds under upright-end and fails under tilted-all; a tall, thin box gets the same rates under
// every rule; reference heights are taken on the settled body, so contact sink is not falling.
#include <stdexcept>

#include <gtest/gtest.h>

#include "metrics/perturbation_success.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

PlacedBody body_of(const Mesh& upright) {
  const PhysicsProfile p = physics_profile("atlas3d");
  return PlacedBody(upright, mass_properties(upright, p.mass, p.density), p, ground_plane());
}

double rate(const PlacedBody& body, const std::string& id, double phi_max, SuccessRule rule, int trials = 40) {
  PerturbationSettings st;
  st.phi_max = {phi_max};
  st.trials = trials;
  st.rule = rule;
  return perturbation_sweep(body, id, st).success_rate[0];
}

TEST(SuccessRules, AWideLowBoxThatRightsItselfStandsOnlyUnderUprightEnd) {
  const PlacedBody body = body_of(test::placed(test::box(1, 1, 0.25)));
  EXPECT_GE(rate(body, "wide-low-box", 0.02, SuccessRule::kUprightEnd), 0.95);
  EXPECT_LT(rate(body, "wide-low-box", 0.02, SuccessRule::kTiltedAll), 0.5);  // its top drops as it settles back
}

TEST(SuccessRules, ATallThinBoxGetsTheSameRatesUnderEveryRule) {
  const PlacedBody body = body_of(test::placed(test::box(0.05, 0.05, 1)));
  for (const double phi : {0.0, 0.01, 0.02, 0.03, 0.04}) {
    const double all = rate(body, "tall-box", phi, SuccessRule::kTiltedAll);
    EXPECT_EQ(rate(body, "tall-box", phi, SuccessRule::kTiltedEnd), all) << "phi_max " << phi;
    EXPECT_EQ(rate(body, "tall-box", phi, SuccessRule::kUprightEnd), all) << "phi_max " << phi;
  }
}

TEST(SuccessRules, AHeavyCubeSinksByItsStaticEquilibriumAndStandsUnderEveryRule) {
  // 1000 kg on four corners: ke * 4 * (delta + thickness) = m g.
  const PlacedBody body = body_of(test::placed(test::box(1, 1, 1)));
  EXPECT_NEAR(body.settled_sink(), 1000 * 9.81 / (4 * 1e5), 1e-12);
  PerturbationSettings st;
  for (SuccessRule rule : {SuccessRule::kTiltedAll, SuccessRule::kTiltedEnd, SuccessRule::kUprightEnd}) {
    st.rule = rule;
    const TrialResult r = run_trial(body, 0, 0, st);
    EXPECT_TRUE(r.success) << success_rule_name(rule) << ": worst deviation " << r.worst_deviation;
    EXPECT_NEAR(r.reference_height, 1 + 1e-5 - body.settled_sink(), 1e-12);  // started on the contact shell
  }
}

TEST(SuccessRules, NamesReadBackAndUnknownOnesAreRefused) {
  for (SuccessRule rule : {SuccessRule::kTiltedAll, SuccessRule::kTiltedEnd, SuccessRule::kUprightEnd})
    EXPECT_EQ(parse_success_rule(success_rule_name(rule)), rule);
  try {
    parse_success_rule("upright");
    FAIL() << "accepted an unknown rule";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tilted-all, tilted-end, upright-end"), std::string::npos);
  }
}

}  // namespace
}  // namespace atlas
