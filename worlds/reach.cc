#include "worlds/reach.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "sim/skills.h"
#include "worlds/mujoco_world.h"

namespace ecaif::worlds {
namespace {

// seed of the pick of robot r at point p in row k: fixed, so the table is reproducible
std::uint64_t PickSeed(std::size_t row, int point) {
  return scenarios::MixSeed(
      0x7265616368ULL, (static_cast<std::uint64_t>(row) << 16) + static_cast<std::uint64_t>(point));
}

// what the scenario declares for robot r with every robot in `postures`: reach(r) minus the
// keep-outs the other robots' postures cast on r
std::vector<bool> Declared(const scenarios::Scenario& s, int r, const std::vector<int>& postures) {
  std::vector<bool> declared(s.grid.points.size(), false);
  for (int p : s.robots[static_cast<std::size_t>(r)].reach)
    declared[static_cast<std::size_t>(p)] = true;
  for (std::size_t q = 0; q < s.robots.size(); ++q) {
    if (static_cast<int>(q) == r) continue;
    const scenarios::Posture& posture = s.robots[q].postures[static_cast<std::size_t>(postures[q])];
    const auto it = posture.keep_out.find(r);
    if (it == posture.keep_out.end()) continue;
    for (int p : it->second) declared[static_cast<std::size_t>(p)] = false;
  }
  return declared;
}

std::string Context(const scenarios::Scenario& s, const ReachRow& row) {
  if (row.varied < 0) return "";
  const scenarios::Robot& other = s.robots[static_cast<std::size_t>(row.varied)];
  return " with " + other.name + " " +
         other
             .postures[static_cast<std::size_t>(row.postures[static_cast<std::size_t>(row.varied)])]
             .name;
}

}  // namespace

ReachTable ComputeReach(const scenarios::Scenario& scenario, const std::string& case_name) {
  const scenarios::Case base =
      case_name.empty() ? scenario.cases.front() : scenarios::FindCase(scenario, case_name);
  std::vector<int> defaults;
  for (std::size_t r = 0; r < scenario.robots.size(); ++r) {
    defaults.push_back(case_name.empty() ? scenario.robots[r].posture : base.postures[r]);
  }
  BoundCell cell = BuildCell(scenario);
  sim::SkillOptions options;
  options.table_z = scenario.grid.table_z;
  std::vector<sim::RobotModel> robots = cell.robots;
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const scenarios::SafetyZone& zone = scenario.robots[r].safety_zone;
    robots[r].config.safety_x_max.reset();
    if (zone.enabled && std::isfinite(zone.x_max)) robots[r].config.safety_x_max = zone.x_max;
  }

  // the rows: each robot's defaults, then each other robot's other postures
  ReachTable table;
  for (std::size_t r = 0; r < scenario.robots.size(); ++r) {
    ReachRow row;
    row.robot = static_cast<int>(r);
    row.postures = defaults;
    table.rows.push_back(row);
    for (std::size_t q = 0; q < scenario.robots.size(); ++q) {
      if (q == r) continue;
      for (std::size_t x = 0; x < scenario.robots[q].postures.size(); ++x) {
        if (static_cast<int>(x) == defaults[q]) continue;
        ReachRow varied = row;
        varied.varied = static_cast<int>(q);
        varied.postures[q] = static_cast<int>(x);
        table.rows.push_back(varied);
      }
    }
  }

  // one pick per row and point, from the row's rest state with object 0 alone at the point
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    ReachRow& row = table.rows[k];
    for (std::size_t p = 0; p < scenario.grid.points.size(); ++p) {
      scenarios::Case c = base;
      c.postures = row.postures;
      c.events.clear();
      c.starts.assign(scenario.objects.size(), static_cast<int>(p));
      ResetToCase(scenario, c, &cell);
      sim::Simulation& simulation = *cell.simulation;
      // every object but the first goes far below the floor, at rest
      sim::SimState state = simulation.SaveState();
      for (std::size_t o = 1; o < cell.object_qpos.size(); ++o) {
        state.qpos[static_cast<std::size_t>(cell.object_qpos[o]) + 2] = -100.0 - o;
      }
      simulation.RestoreState(state);
      sim::SkillRunner skills(simulation, robots, options);
      const Eigen::Vector2d p_W(scenario.grid.points[p].xy[0], scenario.grid.points[p].xy[1]);
      const sim::SkillResult pick = skills.Pick(row.robot, p_W, PickSeed(k, static_cast<int>(p)));
      const bool held = pick.outcome == sim::SkillOutcome::kOk && skills.HeldObject(row.robot) == 0;
      row.reachable.push_back(held);
      row.why.push_back(held ? ""
                             : std::string(sim::SkillOutcomeName(pick.outcome)) +
                                   (pick.detail.empty() ? "" : ": " + pick.detail));
    }
  }
  return table;
}

std::vector<std::vector<int>> PhysicalReach(const scenarios::Scenario& scenario,
                                            const ReachTable& table) {
  std::vector<std::set<int>> reach(scenario.robots.size());
  for (const ReachRow& row : table.rows) {
    for (std::size_t p = 0; p < row.reachable.size(); ++p) {
      if (row.reachable[p]) reach[static_cast<std::size_t>(row.robot)].insert(static_cast<int>(p));
    }
  }
  std::vector<std::vector<int>> out;
  out.reserve(reach.size());
  for (const std::set<int>& points : reach) out.emplace_back(points.begin(), points.end());
  return out;
}

std::vector<std::vector<std::map<int, std::vector<int>>>> PhysicalKeepOut(
    const scenarios::Scenario& scenario, const ReachTable& table) {
  const std::vector<std::vector<int>> reach = PhysicalReach(scenario, table);
  std::vector<std::vector<std::map<int, std::vector<int>>>> keep_out(scenario.robots.size());
  for (std::size_t q = 0; q < scenario.robots.size(); ++q) {
    keep_out[q].resize(scenario.robots[q].postures.size());
  }
  for (const ReachRow& row : table.rows) {
    // the defaults row speaks for the default posture of every other robot
    for (std::size_t q = 0; q < scenario.robots.size(); ++q) {
      if (static_cast<int>(q) == row.robot) continue;
      if (row.varied >= 0 && row.varied != static_cast<int>(q)) continue;
      std::vector<int> blocked;
      for (int p : reach[static_cast<std::size_t>(row.robot)]) {
        if (!row.reachable[static_cast<std::size_t>(p)]) blocked.push_back(p);
      }
      if (!blocked.empty()) {
        keep_out[q][static_cast<std::size_t>(row.postures[q])][row.robot] = blocked;
      }
    }
  }
  return keep_out;
}

std::vector<ReachMismatch> CompareReach(const scenarios::Scenario& scenario,
                                        const ReachTable& table) {
  std::vector<ReachMismatch> mismatches;
  for (const ReachRow& row : table.rows) {
    const std::vector<bool> declared = Declared(scenario, row.robot, row.postures);
    for (std::size_t p = 0; p < declared.size(); ++p) {
      if (declared[p] == row.reachable[p]) continue;
      ReachMismatch m;
      m.robot = row.robot;
      m.varied = row.varied;
      m.posture = row.varied >= 0 ? row.postures[static_cast<std::size_t>(row.varied)] : -1;
      m.point = static_cast<int>(p);
      m.declared = declared[p];
      m.why = row.reachable[p] ? "it picked the object there" : row.why[p];
      mismatches.push_back(m);
    }
  }
  return mismatches;
}

std::string DescribeMismatch(const scenarios::Scenario& scenario, const ReachMismatch& m) {
  ReachRow row;
  row.varied = m.varied;
  row.postures.assign(scenario.robots.size(), 0);
  if (m.varied >= 0) row.postures[static_cast<std::size_t>(m.varied)] = m.posture;
  return "robot " + scenario.robots[static_cast<std::size_t>(m.robot)].name +
         Context(scenario, row) + " at " + scenarios::PointLabel(scenario.grid, m.point) +
         ": the scenario declares it " + (m.declared ? "reachable" : "unreachable") + ", physics " +
         (m.declared ? "does not reach it (" + m.why + ")" : "does (" + m.why + ")");
}

std::string FormatReachTable(const scenarios::Scenario& scenario, const ReachTable& table) {
  std::ostringstream out;
  out << "reach of the MuJoCo cell of " << scenario.name
      << " (+ picked, - not; (x) where the scenario declares otherwise)\n";
  for (const ReachRow& row : table.rows) {
    const std::vector<bool> declared = Declared(scenario, row.robot, row.postures);
    std::string label = scenario.robots[static_cast<std::size_t>(row.robot)].name +
                        (row.varied < 0 ? " (defaults)" : Context(scenario, row));
    out << label << ":";
    for (std::size_t p = 0; p < row.reachable.size(); ++p) {
      out << " " << scenarios::PointLabel(scenario.grid, static_cast<int>(p))
          << (row.reachable[p] ? "+" : "-");
      if (declared[p] != row.reachable[p]) out << (declared[p] ? "(+)" : "(-)");
    }
    out << "\n";
  }
  return out.str();
}

void FillReachFromPhysics(const ReachTable& table, scenarios::Scenario* scenario) {
  const std::vector<std::vector<int>> reach = PhysicalReach(*scenario, table);
  const auto keep_out = PhysicalKeepOut(*scenario, table);
  for (std::size_t r = 0; r < scenario->robots.size(); ++r) {
    scenarios::Robot& robot = scenario->robots[r];
    if (robot.reach_auto) {
      robot.reach = reach[r];
      robot.reach_auto = false;
      if (!scenarios::Contains(robot.reach, robot.home)) {
        throw scenarios::ScenarioError(
            scenario->source + ":1:1: expected the home point of " + robot.name + " (" +
            scenarios::PointLabel(scenario->grid, robot.home) +
            ") in its physical reach (reach: auto), found it unreachable");
      }
    }
    for (std::size_t x = 0; x < robot.postures.size(); ++x) {
      scenarios::Posture& posture = robot.postures[x];
      if (!posture.keep_out_auto) continue;
      posture.keep_out = keep_out[r][x];
      posture.keep_out_auto = false;
    }
  }
}

}  // namespace ecaif::worlds
