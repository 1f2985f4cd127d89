// The scenario reader's errors, message for message: each names the file (or the override),
// the line and column, what was expected and what was found (docs/scenarios.md). The reading
// and saving of valid files is in scenario_test.cc.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/scenario.h"
#include "tests/scenarios/scenario_text.h"

namespace ecaif::scenarios {
namespace {

TEST(ScenarioTest, TinyScenarioParses) {
  const Scenario s = ParseScenario(Tiny(), "t.yaml", "/base");
  EXPECT_EQ(s.robots[0].reach, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.cases[0].postures, (std::vector<int>{0, 0}));
  EXPECT_EQ(s.agent.policy_len, 4);  // default
}

struct BadCase {
  const char* from;
  const char* to;
  const char* message;  // the expected what(), exactly
};

// Tiny() with one line replaced, and the error it gives, one per kind of problem
constexpr BadCase kBadCases[] = {
    {"  tolerance: 0.03", "  tolerance: abc",
     "t.yaml:4:14: expected a number for grid.tolerance, found 'abc'"},
    {"  tolerance: 0.03", "  tolerance: .nan",
     "t.yaml:4:14: expected a finite number for grid.tolerance, found '.nan'"},
    {"  tolerance: 0.03", "  tolerance: .inf",
     "t.yaml:4:14: expected a finite number for grid.tolerance, found '.inf'"},
    {"  tolerance: 0.03", "  tolerance: 0.03\n  colour: red",
     "t.yaml:5:3: expected one of table_z, tolerance, recovery_radius, table, points in grid, "
     "found unknown key "
     "'colour'"},
    {"{name: C, xy: [2, 0]}", "{name: B, xy: [2, 0]}",
     "t.yaml:8:14: expected a unique point name or alias, found 'B' again"},
    {"{name: C, xy: [2, 0]}", "{name: Hb, xy: [2, 0]}",
     "t.yaml:8:14: expected a unique point name or alias, found 'Hb' again"},
    {"reach: [B, A]", "reach: [B, Q]",
     "t.yaml:12:16: expected a grid point (A, B/Hb, C) for robots[0].reach[1], found 'Q'"},
    {"reach: [B, A]", "reach: []",
     "t.yaml:12:12: expected a non-empty list of grid points for robots[0].reach, found an empty "
     "list"},
    {"reach: [B, A]", "reach: [B, C]",
     "t.yaml:11:11: expected the home point of R1 in its reach set, found A outside it"},
    {"reach: [B, A]", "reach: [B, A, B]",
     "t.yaml:12:19: expected each point once in robots[0].reach, found B twice"},
    {"keep_out: {R1: [B]}", "keep_out: {R3: [B]}",
     "t.yaml:20:44: expected a robot name (R1, R2) in robots[1].postures[1].keep_out, found "
     "'R3'"},
    {"keep_out: {R1: [B]}", "keep_out: {R2: [B]}",
     "t.yaml:20:44: expected another robot in robots[1].postures[1].keep_out, found the robot "
     "itself ('R2')"},
    {"    posture: away", "    posture: asleep",
     "t.yaml:21:14: expected a posture of R2 (away, toward) for robots[1].posture, found "
     "'asleep'"},
    {"{at: 2, set_posture", "{at: 5, set_posture",
     "t.yaml:28:14: expected every event of K1 at a timestep in [1, T-1] = [1, 4], found an "
     "event at 5"},
    {"{at: 2, set_posture", "{at: 0, set_posture",
     "t.yaml:28:14: expected an integer in [1, 1073741824] for cases[0].events[0].at, found '0'"},
    {"posture: toward}}", "posture: sideways}}",
     "t.yaml:28:51: expected a posture of R2 for cases[0].events[0].set_posture.posture, found "
     "'sideways'"},
    {"{robot: R2,", "{robot: R9,",
     "t.yaml:28:38: expected a robot name for cases[0].events[0].set_posture.robot, found 'R9'"},
    {"    T: 5", "    T: 5.5", "t.yaml:29:8: expected an integer for cases[0].T, found '5.5'"},
    {"    T: 5", "    T: [5]", "t.yaml:29:8: expected an integer for cases[0].T, found a list"},
    {"    target: C", "    target: C\n    target: A",
     "t.yaml:27:5: expected each key once in cases[0], found 'target' twice"},
    {"    success_tolerance: 0.02\n", "",
     "t.yaml:25:5: expected key 'success_tolerance' in cases[0], found none"},
    {"format: ecaif-scenario/1", "format: ecaif-scenario/2",
     "t.yaml:1:9: expected format ecaif-scenario/1, found 'ecaif-scenario/2'"},
    {"name: tiny", "name: [tiny",
     "t.yaml:3:5: expected valid YAML, found a syntax error: end of sequence flow not found"},
};

TEST(ScenarioTest, ErrorsNameFileLineColumnExpectedAndFound) {
  for (const BadCase& c : kBadCases) {
    EXPECT_EQ(ErrorOf(Replace(Tiny(), c.from, c.to)), c.message) << c.to;
  }
}

TEST(ScenarioTest, OverrideErrorsNameTheOverride) {
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.policy_len=abc"}),
            "override \"agent.policy_len=abc\":1:18: expected an integer for agent.policy_len, "
            "found 'abc'");
  EXPECT_EQ(
      ErrorOf(Tiny(), {"agent.horizon=3"}),
      "override \"agent.horizon=3\":1:1: expected one of policy_len, auto_horizon_max, gamma, "
      "alpha, selection, "
      "planner, si_horizon, si_window, si_policy_prune_threshold, si_state_prune_threshold, "
      "si_prune_penalty, use_utility, use_states_info_gain, a_noise, c_value, observation_model, "
      "prune_mass, "
      "displaced_objects, displacement_probability, drop_probability, drop_landing, drop_radius, "
      "baseline_schedule, b_noise, "
      "learn_A, learn_B, learn_D, lr_pA, lr_pB, lr_pD, pA_scale, pB_scale, pD_scale, "
      "use_param_info_gain in agent, "
      "found unknown "
      "key 'horizon'");
  EXPECT_EQ(ErrorOf(Tiny(), {"cases.K1.T=2"}),
            "override \"cases.K1.T=2\":1:12: expected every event of K1 at a timestep in [1, T-1] "
            "= [1, 1], found an event at 2");
  EXPECT_EQ(ErrorOf(Tiny(), {"cases.K9.T=2"}),
            "override \"cases.K9.T=2\":1:1: expected a case name, found 'K9'");
  EXPECT_EQ(
      ErrorOf(Tiny(), {"policy_len"}),
      "override \"policy_len\":1:1: expected KEY=VALUE (e.g. agent.policy_len=3), found no '='");
  EXPECT_EQ(ErrorOf(Tiny(), {"robots.R1.home=C"}),
            "override \"robots.R1.home=C\":1:16: expected the home point of R1 in its reach set, "
            "found C outside it");
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.a_noise=1"}),
            "override \"agent.a_noise=1\":1:15: expected a number in [0, 1) for agent.a_noise, "
            "found '1'");
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.displaced_objects=sometimes"}),
            "override \"agent.displaced_objects=sometimes\":1:25: expected true, false or auto "
            "for agent.displaced_objects, found 'sometimes'");
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.drop_landing=everywhere"}),
            "override \"agent.drop_landing=everywhere\":1:20: expected anywhere or near_path for "
            "agent.drop_landing, found 'everywhere'");
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.prune_mass=some"}),
            "override \"agent.prune_mass=some\":1:18: expected a number in [0, 1) or auto for "
            "agent.prune_mass, found 'some'");
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.prune_mass=1"}),
            "override \"agent.prune_mass=1\":1:18: expected a number in [0, 1) for "
            "agent.prune_mass, found '1'");
  EXPECT_EQ(ErrorOf(Tiny(), {"agent.drop_radius=0"}),
            "override \"agent.drop_radius=0\":1:19: expected a number in (0, 1e+09] for "
            "agent.drop_radius, found '0'");
}
TEST(ScenarioTest, ObserverErrors) {
  EXPECT_EQ(ErrorOf(Tiny(), {"observer.kind=eyes"}),
            "override \"observer.kind=eyes\":1:15: expected ground_truth or camera for "
            "observer.kind, found 'eyes'");
  auto error = [](const std::string& cameras) {
    return ErrorOf(Tiny(), {"observer.cameras=" + cameras});
  };
  EXPECT_NE(error("[{name: a, position: [0, 0, 1]}]")
                .find("expected both position and look_at in observer.cameras[0]"),
            std::string::npos)
      << error("[{name: a, position: [0, 0, 1]}]");
  EXPECT_NE(error("[{name: a, fovy: 30}]").find("expected fovy in observer.cameras[0] only with"),
            std::string::npos)
      << error("[{name: a, fovy: 30}]");
  EXPECT_NE(error("[{name: a, position: [0, 0, 1], look_at: [0, 0, 1]}]")
                .find("to differ from its position"),
            std::string::npos);
  EXPECT_NE(error("[{name: a}, {name: a}]").find("expected camera names unique"),
            std::string::npos);
  EXPECT_NE(error("[]").find("expected a non-empty list of cameras"), std::string::npos);
  EXPECT_NE(error("[{name: a, width: 8}]").find("observer.cameras[0].width"), std::string::npos)
      << error("[{name: a, width: 8}]");
  EXPECT_NE(error("[{name: a, position: [0, 0, 1], look_at: [0, 0, 0], fovy: 180}]")
                .find("observer.cameras[0].fovy"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Tiny(), {"observer.hue_tolerance=0"}).find("observer.hue_tolerance"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Tiny(), {"observer.view=top"}).find("found unknown key 'view'"),
            std::string::npos);
}

TEST(ScenarioTest, MissingFileIsAnError) {
  EXPECT_THROW(LoadScenario("tests/testdata/no_such_scenario.yaml"), ScenarioError);
}

}  // namespace
}  // namespace ecaif::scenarios
