#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "sim/observer.h"
#include "tests/sim/mujoco_fixture.h"

namespace ecaif::sim {

// The facts of scenarios/data/paper.yaml the sim tests need, read with yaml-cpp (sim itself
// never reads scenario files).
struct PaperData {
  // Grid points in grid order, with aliases resolved to names (UO -> P2).
  std::vector<GridPoint> grid;
  // UR5e safety zone x_max, m.
  std::optional<double> ur5e_x_max;
  // COBOTTA posture toward_P14, rad.
  Eigen::VectorXd cobotta_toward_p14;

  // Index of a point by name or alias; throws std::invalid_argument when unknown.
  int Index(const std::string& name) const {
    for (size_t i = 0; i < grid.size(); ++i) {
      if (grid[i].name == name || aliases[i] == name) return static_cast<int>(i);
    }
    throw std::invalid_argument("no grid point '" + name + "'");
  }
  // x-y of a point by name or alias, m.
  Eigen::Vector2d Xy(const std::string& name) const {
    const GridPoint& p = grid[Index(name)];
    return {p.x, p.y};
  }
  std::vector<std::string> aliases;
};

// Reads paper.yaml.
inline PaperData LoadPaperData() {
  const YAML::Node root = YAML::LoadFile(RepoPath("scenarios/data/paper.yaml"));
  PaperData data;
  for (const YAML::Node& point : root["grid"]["points"]) {
    data.grid.push_back({point["name"].as<std::string>(), point["xy"][0].as<double>(),
                         point["xy"][1].as<double>()});
    data.aliases.push_back(point["alias"] ? point["alias"].as<std::string>() : "");
  }
  for (const YAML::Node& robot : root["robots"]) {
    if (robot["name"].as<std::string>() == "UR5e" && robot["safety_zone"]) {
      data.ur5e_x_max = robot["safety_zone"]["x_max"].as<double>();
    }
    if (robot["name"].as<std::string>() != "COBOTTA") continue;
    for (const YAML::Node& posture : robot["postures"]) {
      if (posture["name"].as<std::string>() != "toward_P14") continue;
      const auto q = posture["q"].as<std::vector<double>>();
      data.cobotta_toward_p14 = Eigen::Map<const Eigen::VectorXd>(q.data(), q.size());
    }
  }
  return data;
}

}  // namespace ecaif::sim
