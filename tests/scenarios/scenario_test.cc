#include "scenarios/scenario.h"
#include "scenarios/model_builder.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/scenarios/scenario_text.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";

TEST(ScenarioTest, LoadsThePaperScenario) {
  const Scenario s = LoadScenario(kPaper);
  ASSERT_EQ(s.grid.points.size(), 15u);
  EXPECT_EQ(FindPoint(s.grid, "UO"), 1);
  EXPECT_EQ(FindPoint(s.grid, "P3"), FindPoint(s.grid, "Int"));
  EXPECT_EQ(PointLabel(s.grid, 3), "CO");
  EXPECT_EQ(PointLabel(s.grid, 14), "P15");
  ASSERT_EQ(s.robots.size(), 2u);
  const Robot& ur5e = s.robots[0];
  const Robot& cobotta = s.robots[1];
  EXPECT_EQ(ur5e.name, "UR5e");
  EXPECT_EQ(ur5e.home, FindPoint(s.grid, "UO"));
  // docs/semantics.md, the paper's cell: UR5e reaches P1, UO, P6, P7, P8, P11, P12, P13, Int, P9,
  // P14, stored in grid order
  std::vector<std::string> reach;
  for (int p : ur5e.reach) reach.push_back(PointLabel(s.grid, p));
  EXPECT_EQ(reach, (std::vector<std::string>{"P1", "UO", "Int", "P6", "P7", "P8", "P9", "P11",
                                             "P12", "P13", "P14"}));
  reach.clear();
  for (int p : cobotta.reach) reach.push_back(PointLabel(s.grid, p));
  EXPECT_EQ(reach, (std::vector<std::string>{"Int", "CO", "P5", "P9", "P10", "P14", "P15"}));
  ASSERT_EQ(cobotta.postures.size(), 2u);
  const Posture& toward = cobotta.postures[FindPosture(cobotta, "toward_P14")];
  ASSERT_EQ(toward.keep_out.count(0), 1u);
  EXPECT_EQ(toward.keep_out.at(0), std::vector<int>{FindPoint(s.grid, "P14")});
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].start, FindPoint(s.grid, "P7"));
  EXPECT_EQ(s.agent.policy_len, 4);
  EXPECT_EQ(s.agent.selection, core::SelectionMode::kDeterministic);
  for (const char* name : {"S1a", "S1b", "S1c", "S2a", "S2b", "S2c"}) {
    const Case& c = FindCase(s, name);
    EXPECT_GE(c.T, 10) << name;
    EXPECT_GT(c.success_tolerance, 0.0) << name;
  }
  EXPECT_EQ(FindCase(s, "S1c").events.size(), 1u);
  EXPECT_EQ(FindCase(s, "S1c").events[0].kind, EventKind::kSetTarget);
  EXPECT_EQ(FindCase(s, "S1c").events[0].point, FindPoint(s.grid, "P5"));
  EXPECT_EQ(FindCase(s, "S2b").postures[1], FindPosture(cobotta, "toward_P14"));
  EXPECT_EQ(FindCase(s, "S2a").postures[1], FindPosture(cobotta, "away"));
  EXPECT_EQ(FindCase(s, "S2c").events[0].kind, EventKind::kSetPosture);
  EXPECT_THROW(FindCase(s, "S9"), ScenarioError);
}

TEST(ScenarioTest, OverridesApplyAfterTheFile) {
  const Scenario s = LoadScenario(
      kPaper, {"agent.policy_len=3", "seed=7", "cases.S1b.T=6", "robots.COBOTTA.posture=toward_P14",
               "agent.selection=stochastic", "robots.UR5e.reach=[P1, UO, P7]"});
  EXPECT_EQ(s.agent.policy_len, 3);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(FindCase(s, "S1b").T, 6);
  EXPECT_EQ(s.agent.selection, core::SelectionMode::kStochastic);
  EXPECT_EQ(s.robots[0].reach.size(), 3u);
  // a case without its own posture takes the (overridden) default; S2a names its own
  EXPECT_EQ(FindCase(s, "S1a").postures[1], 1);
  EXPECT_EQ(FindCase(s, "S2a").postures[1], 0);
}

TEST(ScenarioTest, SaveGivesBackTheSameScenario) {
  const Scenario s = LoadScenario(kPaper, {"agent.gamma=8.5"});
  const std::string text = SaveScenario(s);
  const Scenario again = ParseScenario(text, "saved.yaml", "/");
  EXPECT_EQ(SaveScenario(again), text);
  EXPECT_EQ(again.agent.gamma, 8.5);
  EXPECT_EQ(again.scene, s.scene);
  EXPECT_EQ(again.grid.points[2].xy, s.grid.points[2].xy);
  EXPECT_EQ(FindCase(again, "S2c").events[0].posture, 1);
}

TEST(ScenarioTest, SophisticatedInferenceSettingsAreReadSavedOnlyWithItAndNeedPolicyLenOne) {
  const Scenario si = LoadScenario(kPaper, {"agent.planner=si", "agent.policy_len=1",
                                            "agent.si_horizon=4", "agent.si_window=8"});
  EXPECT_EQ(si.agent.planner, core::PlannerKind::kSophisticated);
  EXPECT_EQ(si.agent.si_horizon, 4);
  EXPECT_EQ(si.agent.si_window, 8.0);
  const std::string text = SaveScenario(si);
  EXPECT_NE(text.find("si_horizon: 4"), std::string::npos) << text;
  EXPECT_EQ(SaveScenario(ParseScenario(text, "saved.yaml", "/")), text);
  // without an SI planner the settings are not written: the paper's scenario.yaml is unchanged
  EXPECT_EQ(SaveScenario(LoadScenario(kPaper)).find("si_horizon"), std::string::npos);
  try {
    LoadScenario(kPaper, {"agent.planner=si_pymdp"});
    ADD_FAILURE() << "policy_len 4 with si_pymdp was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("expected agent.policy_len 1 with agent.planner "
                                         "si_pymdp"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      LoadScenario(kPaper, {"agent.planner=si", "agent.policy_len=1", "agent.si_window=0.5"}),
      ScenarioError);
}

TEST(ScenarioTest, KeepsThePhysicalKeys) {
  const std::string text = Replace(Replace(Tiny(), "  - name: R1\n",
                                           "  - name: R1\n    model: arms/r1.xml\n    base: {xyz: "
                                           "[0.1, 0.2, 0.3], rpy: [0, 0, 1.5]}\n"
                                           "    safety_zone: {x_max: 0.01}\n"),
                                   "{name: rest}", "{name: rest, q: [0.5, -1.0]}");
  const Scenario s = ParseScenario(text, "t.yaml", "/base");
  const Robot& r = s.robots[0];
  EXPECT_EQ(r.model, "/base/arms/r1.xml");
  EXPECT_TRUE(r.has_base);
  EXPECT_EQ(r.base_xyz, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(r.base_rpy[2], 1.5);
  EXPECT_TRUE(r.safety_zone.enabled);
  EXPECT_EQ(r.safety_zone.x_max, 0.01);
  EXPECT_TRUE(std::isinf(r.safety_zone.x_min));
  EXPECT_EQ(r.postures[0].q, (std::vector<double>{0.5, -1.0}));
  EXPECT_FALSE(s.robots[1].has_base);
  // and writes them back
  const Scenario again = ParseScenario(SaveScenario(s), "saved.yaml", "/");
  EXPECT_EQ(again.robots[0].safety_zone.x_max, 0.01);
  EXPECT_EQ(again.robots[0].base_rpy, r.base_rpy);
  EXPECT_EQ(ErrorOf(Replace(text, "{x_max: 0.01}", "{x_top: 0.01}")),
            "t.yaml:13:19: expected one of x_min, x_max, y_min, y_max in robots[0].safety_zone, "
            "found unknown key 'x_top'");
}

TEST(ScenarioTest, AFileThatExtendsAnotherPatchesItAndReplacesItsCases) {
  const Scenario base = LoadScenario(kPaper);
  const Scenario moved =
      LoadScenario(std::string(ECAIF_SOURCE_DIR) + "/scenarios/data/moved_base.yaml");
  EXPECT_EQ(moved.name, "moved_base");
  EXPECT_EQ(moved.source, std::string(ECAIF_SOURCE_DIR) + "/scenarios/data/moved_base.yaml");
  // the base's cell, the patched robot, the base's other robot, the file's own cases
  EXPECT_EQ(moved.grid.points.size(), base.grid.points.size());
  EXPECT_EQ(moved.scene, base.scene);
  const Robot& cobotta = moved.robots[FindRobot(moved, "COBOTTA")];
  EXPECT_EQ(cobotta.base_xyz, (std::array<double, 3>{0.20, -0.10, 0.0}));
  EXPECT_EQ(cobotta.model, base.robots[FindRobot(base, "COBOTTA")].model);
  EXPECT_TRUE(cobotta.reach_auto);
  EXPECT_TRUE(cobotta.postures[FindPosture(cobotta, "toward_P14")].keep_out_auto);
  EXPECT_FALSE(cobotta.postures[FindPosture(cobotta, "away")].keep_out_auto);
  EXPECT_EQ(moved.robots[FindRobot(moved, "UR5e")].base_xyz,
            base.robots[FindRobot(base, "UR5e")].base_xyz);
  ASSERT_EQ(moved.cases.size(), 3u);
  EXPECT_EQ(moved.cases[1].name, "M2");
  EXPECT_EQ(moved.cases[1].starts, (std::vector<int>{FindPoint(moved.grid, "P10")}));
  EXPECT_EQ(moved.cases[0].starts, (std::vector<int>{FindPoint(moved.grid, "P7")}));
  // saved, it stands alone, with the auto marks kept
  const Scenario again = ParseScenario(SaveScenario(moved), "saved.yaml", "/");
  EXPECT_EQ(SaveScenario(again), SaveScenario(moved));
  EXPECT_TRUE(again.robots[FindRobot(again, "COBOTTA")].reach_auto);
  // only a regular file is extended
  try {
    ParseScenario("format: ecaif-scenario/1\nextends: /dev/zero\n", "x.yaml", "/");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "x.yaml:2:10: expected a scenario file (a regular file of at most 16 MiB) to extend, "
              "found none at /dev/zero");
  }
}

TEST(ScenarioTest, AFileThatExtendsAnotherMayReplaceItsObjectsWithItsCases) {
  const Scenario two =
      LoadScenario(std::string(ECAIF_SOURCE_DIR) + "/scenarios/data/two_objects.yaml");
  ASSERT_EQ(two.objects.size(), 2u);
  EXPECT_EQ(two.objects[1].name, "box2");
  EXPECT_EQ(two.robots.size(), 2u);
  const Case& o1 = FindCase(two, "O1");
  EXPECT_EQ(o1.targets, (std::vector<int>{FindPoint(two.grid, "P13"), FindPoint(two.grid, "P5")}));
  EXPECT_EQ(FindCase(two, "O3").targets[0], kNoTarget);
  // objects replaced, cases not: the base's cases name the base's objects
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/objects_without_cases.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f,
                 "format: ecaif-scenario/1\nextends: %s/scenarios/data/paper.yaml\n"
                 "objects:\n  - {name: a, start: P7}\n",
                 ECAIF_SOURCE_DIR);
    std::fclose(f);
  }
  try {
    LoadScenario(path);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ":4:3: expected a list of cases in a file whose list of objects replaces "
                  "the base's, found nothing");
  }
}

TEST(ScenarioTest, ObjectsCarryTheirBoxAndCasesTheirStarts) {
  const Scenario s =
      LoadScenario(kPaper, {"objects.object.size=[0.03, 0.02, 0.04]", "objects.object.mass=0.05",
                            "objects.object.start=P6", "cases.S1b.starts={object: P9}"});
  EXPECT_EQ(s.objects[0].size, (std::array<double, 3>{0.03, 0.02, 0.04}));
  EXPECT_EQ(s.objects[0].mass, 0.05);
  // a case without starts follows the object's start, one with starts keeps its own
  EXPECT_EQ(FindCase(s, "S1a").starts, (std::vector<int>{FindPoint(s.grid, "P6")}));
  EXPECT_EQ(FindCase(s, "S1b").starts, (std::vector<int>{FindPoint(s.grid, "P9")}));
  const Scenario again = ParseScenario(SaveScenario(s), "saved.yaml", "/");
  EXPECT_EQ(again.objects[0].size, s.objects[0].size);
  EXPECT_EQ(FindCase(again, "S1b").starts, FindCase(s, "S1b").starts);
  try {
    LoadScenario(kPaper, {"objects.object.size=[0.03, 0, 0.04]"});
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("expected three edge lengths in (0, 1] m for "
                                         "objects.object.size, found 0"),
              std::string::npos)
        << e.what();
  }
  try {
    LoadScenario(kPaper, {"cases.S1a.starts={box: P9}"});
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_NE(
        std::string(e.what()).find("expected an object name in cases.S1a.starts, found 'box'"),
        std::string::npos)
        << e.what();
  }
}

// Tiny() with a second object, `crate` at C
std::string TwoObjects() {
  return Replace(Tiny(), "  - {name: box, start: A}\n",
                 "  - {name: box, start: A}\n  - {name: crate, start: C}\n");
}

TEST(ScenarioTest, CasesNameATargetPerObject) {
  // `target` is the first object's; the others have none
  const Scenario one = ParseScenario(TwoObjects(), "t.yaml", "/base");
  EXPECT_EQ(one.cases[0].targets, (std::vector<int>{2, kNoTarget}));
  EXPECT_EQ(one.cases[0].starts, (std::vector<int>{0, 2}));
  // `targets` names any, and an event may move one object's target
  const Scenario both = ParseScenario(
      Replace(Replace(TwoObjects(), "    target: C", "    targets: {crate: A, box: B}"),
              "      - {at: 2, set_posture: {robot: R2, posture: toward}}",
              "      - {at: 2, set_target: {crate: Hb}}\n      - {at: 3, set_target: C}"),
      "t.yaml", "/base");
  EXPECT_EQ(both.cases[0].targets, (std::vector<int>{1, 0}));
  ASSERT_EQ(both.cases[0].events.size(), 2u);
  EXPECT_EQ(both.cases[0].events[0].object, 1);
  EXPECT_EQ(both.cases[0].events[0].point, 1);
  EXPECT_EQ(both.cases[0].events[1].object, 0);
  EXPECT_EQ(FinalTargets(both.cases[0]), (std::vector<int>{2, 1}));
  // saved and read back: the same targets and events
  const Scenario again = ParseScenario(SaveScenario(both), "saved.yaml", "/");
  EXPECT_EQ(again.cases[0].targets, both.cases[0].targets);
  EXPECT_EQ(again.cases[0].events[0].object, 1);
  EXPECT_EQ(again.cases[0].events[1].object, 0);
  EXPECT_EQ(SaveScenario(again), SaveScenario(both));
  // an override sets one object's target and keeps the others
  const Scenario moved =
      ParseScenario(TwoObjects(), "t.yaml", "/base", {"cases.K1.targets.crate=B"});
  EXPECT_EQ(moved.cases[0].targets, (std::vector<int>{2, 1}));
}

TEST(ScenarioTest, TargetsAndStartsMustBeDistinctAndNameObjects) {
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "    target: C", "    target: C\n    targets: {box: B}")),
            "t.yaml:28:14: expected one of target, targets in cases[0], found both");
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "    target: C\n", "")),
            "t.yaml:26:5: expected key 'target' (or 'targets') in cases[0], found none");
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "    target: C", "    targets: {ball: B}")),
            "t.yaml:27:15: expected an object name in cases[0].targets, found 'ball'");
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "    target: C", "    targets: {}")),
            "t.yaml:27:14: expected a map from object name to grid point for cases[0].targets, "
            "found a map");
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "    target: C", "    targets: {box: B, crate: B}")),
            "t.yaml:27:14: expected distinct targets in cases[0], found box and crate both at Hb");
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "    target: C", "    target: C\n    starts: {box: C}")),
            "t.yaml:1:1: expected distinct starts in case K1, found box and crate both at C");
  EXPECT_EQ(ErrorOf(Replace(TwoObjects(), "{at: 2, set_posture: {robot: R2, posture: toward}}",
                            "{at: 2, set_target: {box: B, crate: C}}")),
            "t.yaml:29:29: expected a point or one entry {OBJECT: point} for "
            "cases[0].events[0].set_target, found 2 entries");
}
TEST(ScenarioTest, TheDisplacedObjectSettingIsSavedWhenItIsNotAuto) {
  // auto, the default, is not written, and a fault-free file writes no probability either
  const std::string plain = SaveScenario(LoadScenario(kPaper));
  EXPECT_EQ(plain.find("displace"), std::string::npos) << plain;
  // auto with slips: the models have the values, so their probability is written, and the
  // saved file resolves to the same models
  const Scenario slips = LoadScenario(kPaper, {"faults.grasp_slip.probability=0.1"});
  EXPECT_EQ(slips.agent.displaced_objects, DisplacedObjects::kAuto);
  EXPECT_TRUE(ModelsDisplacedObjects(slips));
  const std::string text = SaveScenario(slips);
  EXPECT_EQ(text.find("displaced_objects"), std::string::npos) << text;
  EXPECT_NE(text.find("displacement_probability: 0.01"), std::string::npos) << text;
  EXPECT_TRUE(ModelsDisplacedObjects(ParseScenario(text, "saved.yaml", "/")));
  // an explicit choice is written and read back
  for (const char* value : {"true", "false"}) {
    const Scenario s = LoadScenario(kPaper, {"faults.grasp_slip.probability=0.1",
                                             std::string("agent.displaced_objects=") + value});
    const Scenario again = ParseScenario(SaveScenario(s), "saved.yaml", "/");
    EXPECT_EQ(again.agent.displaced_objects, s.agent.displaced_objects) << value;
    EXPECT_EQ(ModelsDisplacedObjects(again), std::string(value) == "true") << value;
  }
}

TEST(ScenarioTest, ThePlannersCutIsTheUnintendedChangesMassUnderFaultsOnAuto) {
  // fault-free on auto: exact, and nothing written
  const Scenario plain = LoadScenario(kPaper);
  EXPECT_TRUE(plain.agent.prune_mass_auto);
  EXPECT_EQ(PlannerPruneMass(plain), 0.0);
  EXPECT_EQ(MakeAgentOptions(plain).planner.prune_mass, 0.0);
  EXPECT_EQ(SaveScenario(plain).find("prune_mass"), std::string::npos);
  // slips on auto: drop_probability + displacement_probability, for the agents of a run only
  const Scenario slips =
      LoadScenario(kPaper, {"faults.grasp_slip.probability=0.1", "agent.drop_probability=0.03"});
  EXPECT_DOUBLE_EQ(PlannerPruneMass(slips), 0.03 + 0.01);
  EXPECT_DOUBLE_EQ(MakeAgentOptions(slips).planner.prune_mass, 0.04);
  EXPECT_DOUBLE_EQ(MakeAgentOptions(slips, 3).planner.prune_mass, 0.04);
  EXPECT_EQ(MakeAgentOptions(slips.agent).planner.prune_mass, 0.0);
  EXPECT_EQ(SaveScenario(slips).find("prune_mass"), std::string::npos);
  // a number the file gives wins, 0 included, and is written and read back
  for (const char* value : {"0", "0.005"}) {
    const Scenario s = LoadScenario(
        kPaper, {"faults.grasp_slip.probability=0.1", std::string("agent.prune_mass=") + value});
    EXPECT_FALSE(s.agent.prune_mass_auto) << value;
    EXPECT_EQ(PlannerPruneMass(s), std::stod(value)) << value;
    const Scenario again = ParseScenario(SaveScenario(s), "saved.yaml", "/");
    EXPECT_FALSE(again.agent.prune_mass_auto) << value;
    EXPECT_EQ(PlannerPruneMass(again), std::stod(value)) << value;
  }
  EXPECT_TRUE(LoadScenario(kPaper, {"agent.prune_mass=0.1", "agent.prune_mass=auto"})
                  .agent.prune_mass_auto);
}

TEST(ScenarioTest, TheInDepthSearchCutsTheNoisesTailsOnAuto) {
  const std::vector<std::string> si = {"agent.planner=si", "agent.policy_len=1"};
  const Scenario plain = LoadScenario(kPaper, si);
  EXPECT_EQ(PlannerPruneMass(plain), core::kSearchTailMass);
  EXPECT_EQ(MakeAgentOptions(plain).planner.prune_mass, core::kSearchTailMass);
  EXPECT_EQ(SaveScenario(plain).find("prune_mass"), std::string::npos);
  // with faults, the unintended changes' mass as well
  std::vector<std::string> slips = si;
  slips.emplace_back("faults.grasp_slip.probability=0.1");
  EXPECT_DOUBLE_EQ(PlannerPruneMass(LoadScenario(kPaper, slips)), core::kSearchTailMass + 0.02);
  // pymdp's search, and a number the file gives, as before
  EXPECT_EQ(PlannerPruneMass(LoadScenario(kPaper, {"agent.planner=si_pymdp", "agent.policy_len=1"})),
            0.0);
  std::vector<std::string> exact = si;
  exact.emplace_back("agent.prune_mass=0");
  EXPECT_EQ(PlannerPruneMass(LoadScenario(kPaper, exact)), 0.0);
}

TEST(ScenarioTest, TheObserverIsTheGroundTruthByDefaultAndSavedOnlyWhenItIsNot) {
  const Scenario plain = LoadScenario(kPaper);
  EXPECT_EQ(plain.observer.kind, ObserverKind::kGroundTruth);
  EXPECT_TRUE(plain.observer.cameras.empty());
  EXPECT_EQ(SaveScenario(plain).find("observer"), std::string::npos);
  // the camera observer with the cell's cameras
  const Scenario camera = LoadScenario(kPaper, {"observer.kind=camera"});
  EXPECT_EQ(camera.observer.kind, ObserverKind::kCamera);
  const std::string text = SaveScenario(camera);
  EXPECT_NE(text.find("observer:\n  kind: camera\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("cameras"), std::string::npos) << text;
  EXPECT_EQ(ParseScenario(text, "saved.yaml", "/").observer.kind, ObserverKind::kCamera);
  // cameras of the file: placed ones (position, look_at, fovy) and the cell's own (a name)
  const Scenario placed = LoadScenario(
      kPaper, {"observer={kind: camera, cameras: [{name: side, position: [0.8, 0.1, 0.9], "
               "look_at: [-0.1, 0.05, 0], fovy: 50, width: 320, height: 240}, "
               "{name: overhead}], hue_tolerance: 9, min_pixels: 4}"});
  ASSERT_EQ(placed.observer.cameras.size(), 2u);
  const ObserverCamera& side = placed.observer.cameras[0];
  EXPECT_TRUE(side.placed);
  EXPECT_EQ(side.position, (std::array<double, 3>{0.8, 0.1, 0.9}));
  EXPECT_EQ(side.look_at, (std::array<double, 3>{-0.1, 0.05, 0.0}));
  EXPECT_EQ(side.fovy, 50.0);
  EXPECT_EQ(side.width, 320);
  EXPECT_EQ(side.height, 240);
  const ObserverCamera& overhead = placed.observer.cameras[1];
  EXPECT_FALSE(overhead.placed);
  EXPECT_EQ(overhead.width, 640);
  EXPECT_EQ(placed.observer.hue_tolerance, 9.0);
  EXPECT_EQ(placed.observer.min_pixels, 4);
  const std::string saved = SaveScenario(placed);
  const Scenario again = ParseScenario(saved, "saved.yaml", "/");
  EXPECT_EQ(SaveScenario(again), saved);
  EXPECT_TRUE(again.observer.cameras[0].placed);
  EXPECT_FALSE(again.observer.cameras[1].placed);
  EXPECT_EQ(saved.find("fovy", saved.find("name: overhead")), std::string::npos) << saved;
  // a ground-truth observer with other segmentation settings is written too
  EXPECT_NE(SaveScenario(LoadScenario(kPaper, {"observer.min_pixels=3"})).find("observer"),
            std::string::npos);
}

}  // namespace
}  // namespace ecaif::scenarios
