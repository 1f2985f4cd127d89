#include "scenarios/optimal_agent.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <utility>

namespace ecaif::scenarios {
namespace {

// a state as one key: hands then objects (postures do not change during a search)
std::vector<int> KeyOf(const DiscreteState& state) {
  std::vector<int> key = state.hands;
  key.insert(key.end(), state.objects.begin(), state.objects.end());
  return key;
}

}  // namespace

std::optional<std::vector<RobotAction>> ShortestPlan(const Scenario& scenario,
                                                     const DiscreteState& state,
                                                     const std::vector<int>& targets) {
  if (Succeeds(scenario, state, targets)) return std::vector<RobotAction>{};
  // every move of every robot, in robot then reach order
  std::vector<RobotAction> moves;
  for (std::size_t r = 0; r < scenario.robots.size(); ++r) {
    for (int w : scenario.robots[r].reach) moves.push_back({static_cast<int>(r), w});
  }
  // breadth-first: each state's parent and the move that reached it
  struct Visit {
    std::size_t parent;
    RobotAction move;
  };
  std::vector<DiscreteState> states = {state};
  std::vector<Visit> visits = {{0, {}}};
  std::map<std::vector<int>, std::size_t> seen = {{KeyOf(state), 0}};
  for (std::size_t next = 0; next < states.size(); ++next) {
    for (const RobotAction& move : moves) {
      Transition t = ApplyRules(scenario, states[next], move);
      if (t.next == states[next]) continue;  // infeasible, blocked or nothing lasting
      if (!seen.emplace(KeyOf(t.next), states.size()).second) continue;
      const bool done = Succeeds(scenario, t.next, targets);
      states.push_back(std::move(t.next));
      visits.push_back({next, move});
      if (!done) continue;
      std::vector<RobotAction> plan;
      for (std::size_t at = states.size() - 1; at != 0; at = visits[at].parent) {
        plan.push_back(visits[at].move);
      }
      std::reverse(plan.begin(), plan.end());
      return plan;
    }
  }
  return std::nullopt;
}

std::optional<DiscreteState> StateOfObservation(const WorldObservation& observation) {
  DiscreteState state;
  for (const std::optional<int>& hand : observation.hands) {
    if (!hand) return std::nullopt;
    state.hands.push_back(*hand);
  }
  for (std::size_t i = 0; i < observation.objects.size(); ++i) {
    const std::optional<int>& object = observation.objects[i];
    if (!object) return std::nullopt;
    state.objects.push_back(observation.off_centre(i) ? OffCentre(*object) : *object);
  }
  state.postures = observation.postures;
  return state;
}

void OptimalAgent::Reset(const Case& c, std::uint64_t seed) {
  static_cast<void>(c);
  static_cast<void>(seed);
}

void OptimalAgent::Act(const TimestepStart& start, AgentCell& cell) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  const std::optional<DiscreteState> state = StateOfObservation(cell.Observe());
  std::optional<std::vector<RobotAction>> plan;
  if (state) plan = ShortestPlan(scenario_, *state, start.targets);
  DecisionRecord rec;
  rec.timestep = start.timestep;
  rec.probability = 1.0;
  rec.latency_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  rec.action = {0, -1};  // no plan from here (or off the grid): Stop
  if (plan && !plan->empty()) {
    rec.action = plan->front();
    rec.controller = rec.action.robot;
    cell.Send(rec);
  } else {
    cell.Record(rec);
  }
}

}  // namespace ecaif::scenarios
