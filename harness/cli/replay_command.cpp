#include "harness/cli/replay_command.h"

#include <cstdio>
#include <memory>

#include "engine/mesh/load_upright.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/run/replay_trial.h"

namespace atlas {

std::function<int()> add_replay_command(CLI::App& app) {
  struct Args {
    std::string mesh, up = "+z", profile = "atlas3d", platform = "plane", success_rule = "upright-end";
    double phi_x = 0, phi_y = 0, extent = 0, T = 2.0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Replay one perturbation trial: tilt MESH by R_y(phi_y) R_x(phi_x), drop it, and print its top "
      "height and tilt every 0.1 s and the verdict under --success-rule.");
  cmd->add_option("mesh", a->mesh, "mesh file")->required();
  cmd->add_option("--phi-x", a->phi_x, "tilt about x, rad")->required();
  cmd->add_option("--phi-y", a->phi_y, "tilt about y, rad")->required();
  cmd->add_option("--up", a->up, "up axis of the file")->capture_default_str()->check(up_axis_spec());
  cmd->add_option("--profile", a->profile, "physics profile")->capture_default_str()->check(profile_name());
  cmd->add_option("--extent", a->extent, "scale so the largest side is this many metres (0: keep units)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--T", a->T, "simulated time, s")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--platform", a->platform, "plane, incline:DEG or sphere:RADIUS")
      ->capture_default_str()
      ->check(platform_spec());
  cmd->add_option("--success-rule", a->success_rule, "upright-end, tilted-end or tilted-all")
      ->capture_default_str()
      ->check(success_rule_name());
  return when_parsed(cmd, "replay", [=] {
    // Every value is checked before the mesh is read.
    const ReplaySettings st = replay_settings({a->phi_x, a->phi_y, a->T, a->profile, a->platform, a->success_rule});
    const Replay r = replay_trial(load_upright(a->mesh, a->up, st.profile.mass, a->extent), st);
    const TrialResult& t = r.trial;
    std::printf("%8s %12s %10s\n", "t_s", "top_m", "tilt_deg");
    for (size_t k = 0; k < t.samples.size(); ++k)
      if ((k + 1) % 5 == 0)
        std::printf("%8.2f %12.6f %10.4f\n", t.samples[k].t, t.samples[k].height, t.samples[k].tilt_deg);
    std::printf("platform %s\n", r.platform.c_str());
    std::printf(
        "initial top %.6f m, reference top %.6f m (%s, settled), worst judged deviation %.4f %%, final tilt %.4f deg, "
        "contacts %s: %s\n",
        t.initial_height, t.reference_height, r.rule.c_str(), 100 * t.worst_deviation, t.final_tilt_deg,
        r.contacts.c_str(), t.success ? "SUCCESS" : "FAILURE");
  });
}

}  // namespace atlas
