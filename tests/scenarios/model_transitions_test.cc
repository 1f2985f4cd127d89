// Where the models expect a dropped object to land (scenarios/model_transitions.h): the points
// near a carry's path, or anywhere, and the B column of a carry that may drop its object.

#include "scenarios/model_transitions.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/model_builder.h"
#include "scenarios/rules.h"
#include "scenarios/scenario.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";

// the indices of the named points, in grid order
std::vector<int> Points(const Grid& grid, const std::vector<std::string>& names) {
  std::vector<int> points;
  points.reserve(names.size());
  for (const std::string& name : names) points.push_back(FindPoint(grid, name));
  std::sort(points.begin(), points.end());
  return points;
}

TEST(DropLandingTest, ThePointsNearTheStraightLineOfTheCarryAndTheHome) {
  const Scenario s = LoadScenario(kPaper);
  const Grid& g = s.grid;
  const auto p = [&](const char* name) { return FindPoint(g, name); };
  // P7 (-0.36, 0) to P12 (-0.36, -0.12): a line of x = -0.36; its neighbours P6, P8, P11 and
  // P13 are 0.12 m from it, so within 0.05 m only the two ends and UR5e's home UO (P2)
  EXPECT_EQ(internal::DropLandingPoints(g, p("P7"), p("P12"), p("UO"), 0.05),
            Points(g, {"P7", "P12", "UO"}));
  // within 0.125 m the four neighbours too, and P1 (-0.40, 0.10), 0.108 m from P7
  EXPECT_EQ(internal::DropLandingPoints(g, p("P7"), p("P12"), p("UO"), 0.125),
            Points(g, {"P1", "P6", "P7", "P8", "P11", "P12", "P13", "UO"}));
  // P7 to Int (-0.08, 0.10): P8 (-0.24, 0) is 0.040 m from the line, UO (-0.24, 0.10) 0.054
  EXPECT_EQ(internal::DropLandingPoints(g, p("P7"), p("Int"), p("P1"), 0.05),
            Points(g, {"P1", "P7", "P8", "Int"}));
  EXPECT_EQ(internal::DropLandingPoints(g, p("P7"), p("Int"), p("P1"), 0.055),
            Points(g, {"P1", "UO", "P7", "P8", "Int"}));
  // Int to P5 along y = 0.10 passes over CO, COBOTTA's home
  EXPECT_EQ(internal::DropLandingPoints(g, p("Int"), p("P5"), p("CO"), 0.05),
            Points(g, {"Int", "CO", "P5"}));
  // a carry that ends where it starts: the point and the home
  EXPECT_EQ(internal::DropLandingPoints(g, p("P9"), p("P9"), p("CO"), 0.05),
            Points(g, {"P9", "CO"}));
}

// the entries of the column of `from` in the B of UR5e's Move to `to` in S1b's EC-AIF model,
// with `overrides`: next joint index -> probability
std::vector<std::pair<long, double>> CarryColumn(const std::vector<std::string>& overrides,
                                                 const char* from, const char* to) {
  const Scenario s = LoadScenario(kPaper, overrides);
  const Case& c = FindCase(s, "S1b");
  const ControllerModel cm = BuildEcaifModel(s, c, 0);
  const int ur5e = FindRobot(s, "UR5e");
  DiscreteState holding = InitialState(s, c);
  holding.hands[static_cast<std::size_t>(ur5e)] = FindPoint(s.grid, from);
  holding.objects[0] = FindPoint(s.grid, from);
  const auto control = std::find_if(
      cm.controls.begin(), cm.controls.end(),
      [&](const RobotAction& a) { return a.robot == ur5e && a.point == FindPoint(s.grid, to); });
  const core::SparseMatrix& B =
      cm.model.B[0][static_cast<std::size_t>(control - cm.controls.begin())];
  std::vector<std::pair<long, double>> column;
  for (core::SparseMatrix::InnerIterator it(B, JointIndex(cm, holding)); it; ++it) {
    column.emplace_back(it.row(), it.value());
  }
  return column;
}

TEST(DropLandingTest, ACarryDropsItsObjectEvenlyOverTheLandingPointsBothWays) {
  // no displacement, so that the column holds the carry and its drops alone
  const std::vector<std::string> anywhere = {"agent.displaced_objects=true",
                                             "agent.displacement_probability=0"};
  std::vector<std::string> near = anywhere;
  near.push_back("agent.drop_landing=near_path");
  // a column of `values` landing values (points x centred or off-centre): the drop that lands
  // centred where the carry arrives is the arrival itself, so one entry carries 0.99 (1 -
  // agent.drop_probability) and its share of the drop, the others 0.01 / values each
  const auto check = [](const std::vector<std::pair<long, double>>& column, int values) {
    ASSERT_EQ(column.size(), static_cast<std::size_t>(values));
    const double share = 0.01 / values;
    double sum = 0.0;
    int arrived = 0;
    for (const auto& entry : column) {
      sum += entry.second;
      if (entry.second > 0.5) {
        ++arrived;
        EXPECT_NEAR(entry.second, 0.99 + share, 1e-15);
      } else {
        EXPECT_NEAR(entry.second, share, 1e-15);
      }
    }
    EXPECT_EQ(arrived, 1);
    EXPECT_NEAR(sum, 1.0, 1e-12);
  };
  // near the path: P7, P12 and UO
  check(CarryColumn(near, "P7", "P12"), 2 * 3);
  // P7 to Int: P7, P8, Int and UR5e's home UO (0.054 m from the line, in as the home)
  check(CarryColumn(near, "P7", "Int"), 2 * 4);
  // anywhere (the default): every one of the 15 points
  check(CarryColumn(anywhere, "P7", "P12"), 2 * 15);
}

}  // namespace
}  // namespace ecaif::scenarios
