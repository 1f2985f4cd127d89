// The look-ups of scenarios/scenario.h by name (points, robots, objects, postures, cases) and
// the facts derived from a scenario (TrueScenario, whether faults displace objects and the models
// carry displaced-object values, a case's final targets). Split from scenario.cc, which reads and
// writes the format.

#include "scenarios/scenario.h"

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenarios/scenario_yaml.h"
#include "scenarios/yaml_error.h"

namespace ecaif::scenarios {

int FindPoint(const Grid& grid, std::string_view name) {
  for (std::size_t i = 0; i < grid.points.size(); ++i) {
    if (grid.points[i].name == name ||
        (!grid.points[i].alias.empty() && grid.points[i].alias == name)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

const std::string& PointLabel(const Grid& grid, int index) {
  const GridPoint& p = grid.points[static_cast<std::size_t>(index)];
  return p.alias.empty() ? p.name : p.alias;
}

int FindRobot(const Scenario& scenario, std::string_view name) {
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    if (scenario.robots[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int FindObject(const Scenario& scenario, std::string_view name) {
  for (std::size_t i = 0; i < scenario.objects.size(); ++i) {
    if (scenario.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool UnmodelledFacts::empty() const {
  return obstacles.empty() &&
         std::all_of(unreachable.begin(), unreachable.end(),
                     [](const std::vector<int>& points) { return points.empty(); });
}

Scenario TrueScenario(Scenario scenario) {
  scenario.obstacles = scenario.unmodelled.obstacles;
  for (std::size_t r = 0; r < scenario.robots.size() && r < scenario.unmodelled.unreachable.size();
       ++r) {
    std::vector<int>& reach = scenario.robots[r].reach;
    const std::vector<int>& out = scenario.unmodelled.unreachable[r];
    reach.erase(std::remove_if(reach.begin(), reach.end(), [&](int p) { return Contains(out, p); }),
                reach.end());
  }
  return scenario;
}

bool FaultsDisplaceObjects(const Scenario& scenario) {
  const FaultSettings& f = scenario.faults;
  return f.grasp_slip.probability > 0.0 ||
         (f.disturbance.probability > 0.0 && f.disturbance.object_push > 0.0);
}

bool ModelsDisplacedObjects(const Scenario& scenario) {
  switch (scenario.agent.displaced_objects) {
    case DisplacedObjects::kOn:
      return true;
    case DisplacedObjects::kOff:
      return false;
    case DisplacedObjects::kAuto:
      break;
  }
  return FaultsDisplaceObjects(scenario);
}

double PlannerPruneMass(const Scenario& scenario) {
  const AgentSettings& a = scenario.agent;
  if (!a.prune_mass_auto) return a.prune_mass;
  const double search_cut = core::AutoPruneMass(a.planner);
  if (!ModelsDisplacedObjects(scenario)) return search_cut;
  return std::min(search_cut + a.drop_probability + a.displacement_probability, 0.5);
}

std::vector<int> FinalTargets(const Case& c) {
  std::vector<int> targets = c.targets;
  for (const Event& e : c.events) {
    if (e.kind == EventKind::kSetTarget) targets[static_cast<std::size_t>(e.object)] = e.point;
  }
  return targets;
}

int FindPosture(const Robot& robot, std::string_view name) {
  for (std::size_t i = 0; i < robot.postures.size(); ++i) {
    if (robot.postures[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const Case& FindCase(const Scenario& scenario, std::string_view name) {
  std::vector<std::string> names;
  for (const Case& c : scenario.cases) {
    if (c.name == name) return c;
    names.push_back(c.name);
  }
  ThrowYamlError<ScenarioError>(scenario.source, YAML::Mark::null_mark(),
                                "expected a case of the scenario (" + internal::Join(names) +
                                    "), found '" + std::string(name) + "'");
}

bool Contains(const std::vector<int>& points, int point) {
  return std::binary_search(points.begin(), points.end(), point);
}

}  // namespace ecaif::scenarios
