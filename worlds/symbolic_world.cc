#include "worlds/symbolic_world.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace ecaif::worlds {

SymbolicWorld::SymbolicWorld(scenarios::Scenario scenario)
    : scenario_(scenarios::TrueScenario(std::move(scenario))) {
  if (scenario_.cases.empty())
    throw std::invalid_argument("SymbolicWorld: the scenario has no case");
  Reset(scenario_.cases.front(), 0);
}

void SymbolicWorld::Reset(const scenarios::Case& c, std::uint64_t /*seed*/) {
  if (c.postures.size() != scenario_.robots.size()) {
    throw std::invalid_argument("SymbolicWorld::Reset: expected one posture per robot (" +
                                std::to_string(scenario_.robots.size()) + "), found " +
                                std::to_string(c.postures.size()));
  }
  state_ = scenarios::InitialState(scenario_, c);
}

scenarios::WorldObservation SymbolicWorld::Observe() const {
  scenarios::WorldObservation obs;
  for (int h : state_.hands) obs.hands.emplace_back(h);
  for (int o : state_.objects) obs.objects.emplace_back(o);
  obs.postures = state_.postures;
  return obs;
}

scenarios::ActionResult SymbolicWorld::Apply(const scenarios::RobotAction& action) {
  const int num_robots = static_cast<int>(scenario_.robots.size());
  const int num_points = static_cast<int>(scenario_.grid.points.size());
  if (action.robot < 0 || action.robot >= num_robots || action.point >= num_points) {
    throw std::invalid_argument(
        "SymbolicWorld::Apply: expected robot in [0, " + std::to_string(num_robots) +
        ") and point < " + std::to_string(num_points) + ", found robot " +
        std::to_string(action.robot) + " point " + std::to_string(action.point));
  }
  scenarios::Transition t = scenarios::ApplyRules(scenario_, state_, action);
  // the object grasped lies at the point; the one placed lay at the hand
  int object = -1;
  const int at = t.outcome == scenarios::Outcome::kGrasped  ? action.point
                 : t.outcome == scenarios::Outcome::kPlaced ? state_.hands[action.robot]
                                                            : scenarios::kNoPoint;
  for (std::size_t o = 0; o < state_.objects.size() && at != scenarios::kNoPoint; ++o) {
    if (state_.objects[o] == at) {
      object = static_cast<int>(o);
      break;
    }
  }
  state_ = std::move(t.next);
  return {t.outcome, std::move(t.text), object};
}

void SymbolicWorld::SetPosture(int robot, int posture) {
  if (robot < 0 || robot >= static_cast<int>(scenario_.robots.size()) || posture < 0 ||
      posture >= static_cast<int>(scenario_.robots[robot].postures.size())) {
    throw std::invalid_argument("SymbolicWorld::SetPosture: robot " + std::to_string(robot) +
                                " posture " + std::to_string(posture) + " out of range");
  }
  state_.postures[robot] = posture;
}

bool SymbolicWorld::IsSuccess(const std::vector<int>& targets) const {
  return scenarios::Succeeds(scenario_, state_, targets);
}

}  // namespace ecaif::worlds
