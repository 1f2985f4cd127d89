#include "scenarios/episode_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/agent.h"
#include "scenarios/optimal_agent.h"
#include "scenarios/rules.h"

namespace ecaif::scenarios {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// one hand or object value through both observation faults
std::optional<int> PerturbValue(std::optional<int> value, const FaultSettings& faults,
                                int num_points, ObservationFaultStreams* streams,
                                ObservationFaultCounts* counts) {
  // fixed draws per value: noise (whether, which other point), then drop (whether)
  const double noise_u = core::UniformUnit(streams->noise);
  const double other_u = core::UniformUnit(streams->noise);
  const double drop_u = core::UniformUnit(streams->drop);
  if (value && num_points > 1 && noise_u < faults.observation_noise) {
    const int shift = 1 + std::min(num_points - 2, static_cast<int>(other_u * (num_points - 1)));
    value = (*value + shift) % num_points;
    if (counts != nullptr) ++counts->noisy;
  }
  if (value && drop_u < faults.dropped_observations) {
    value.reset();
    if (counts != nullptr) ++counts->dropped;
  }
  return value;
}

// throws EpisodeTimeout when the episode has run past its limit
void CheckDeadline(const EpisodeOptions& options, Clock::time_point start, int tau) {
  if (options.wall_time_limit_s <= 0) return;
  if (Seconds(Clock::now() - start) <= options.wall_time_limit_s) return;
  char limit[32];
  std::snprintf(limit, sizeof(limit), "%g", options.wall_time_limit_s);
  throw EpisodeTimeout(std::string("episode exceeded its wall-clock limit of ") + limit +
                       " s at timestep " + std::to_string(tau));
}

// adds each object's observed point to its route unless it repeats the last one (an object off
// the grid adds nothing)
void AppendRoutes(const WorldObservation& obs, std::vector<std::vector<int>>* routes) {
  routes->resize(obs.objects.size());
  for (std::size_t o = 0; o < obs.objects.size(); ++o) {
    std::vector<int>& route = (*routes)[o];
    const std::optional<int>& where = obs.objects[o];
    if (where && (route.empty() || route.back() != *where)) route.push_back(*where);
  }
}

// why an episode that ran out its timesteps (or lost an object) did not succeed
FailureCause CauseOfFailure(const Scenario& scenario, const World& world,
                            const std::vector<int>& targets, bool success, bool lost,
                            int failed_grasps_in_a_row) {
  if (success) return FailureCause::kNone;
  if (lost) return FailureCause::kObjectLost;
  // the observation as the agents' models can read it: without displaced-object values an
  // off-centre object is seen at its point
  WorldObservation observation = world.Observe();
  if (!ModelsDisplacedObjects(scenario)) observation.objects_off_centre.clear();
  const std::optional<DiscreteState> seen = StateOfObservation(observation);
  if (seen && Succeeds(scenario, *seen, targets)) return FailureCause::kFalseSuccess;
  if (failed_grasps_in_a_row >= 2) return FailureCause::kGraspFailedRepeatedly;
  return FailureCause::kTimeout;
}

}  // namespace

const char* FailureCauseName(FailureCause cause) {
  switch (cause) {
    case FailureCause::kNone:
      return "none";
    case FailureCause::kObjectLost:
      return "object_lost";
    case FailureCause::kFalseSuccess:
      return "false_success";
    case FailureCause::kGraspFailedRepeatedly:
      return "grasp_failed_repeatedly";
    case FailureCause::kTimeout:
      return "timeout";
    case FailureCause::kError:
      return "error";
  }
  return "unknown";
}

ObservationFaultStreams::ObservationFaultStreams(std::uint64_t seed)
    : noise(MixSeed(seed, kFaultStreamObservationNoise)),
      drop(MixSeed(seed, kFaultStreamDroppedObservations)) {}

WorldObservation PerturbObservation(const WorldObservation& truth, const FaultSettings& faults,
                                    int num_points, ObservationFaultStreams* streams,
                                    ObservationFaultCounts* counts) {
  WorldObservation seen = truth;
  for (std::optional<int>& hand : seen.hands) {
    hand = PerturbValue(hand, faults, num_points, streams, counts);
  }
  for (std::size_t i = 0; i < seen.objects.size(); ++i) {
    const std::optional<int> truth_value = seen.objects[i];
    seen.objects[i] = PerturbValue(truth_value, faults, num_points, streams, counts);
    // a value reported wrong or dropped says nothing of how the object lies
    if (seen.objects[i] != truth_value && i < seen.objects_off_centre.size()) {
      seen.objects_off_centre[i] = false;
    }
  }
  return seen;
}

CaseModels BuildCaseModels(const Scenario& scenario, const Case& c, AgentKind kind) {
  CaseModels models;
  models.kind = kind;
  if (kind == AgentKind::kOptimal) return models;
  for (std::size_t r = 0; r < scenario.robots.size(); ++r) {
    models.controllers.push_back(BuildControllerModel(scenario, c, kind, static_cast<int>(r)));
  }
  return models;
}

std::string DecisionOutcomeName(const DecisionRecord& decision) {
  return decision.sent ? OutcomeName(decision.outcome) : "not_sent";
}

EpisodeResult RunEpisode(const Scenario& scenario, const Case& c, const CaseModels& models,
                         std::uint64_t seed, World& world, const EpisodeOptions& options) {
  const bool optimal = models.kind == AgentKind::kOptimal;
  if (models.controllers.size() != (optimal ? 0 : scenario.robots.size())) {
    throw std::invalid_argument("RunEpisode: expected one model per robot (" +
                                std::to_string(optimal ? 0 : scenario.robots.size()) +
                                ", none for the optimal agent), found " +
                                std::to_string(models.controllers.size()));
  }
  const Clock::time_point start = Clock::now();
  EpisodeResult result;
  EpisodeRecord& ep = result.episode;
  ep.case_name = c.name;
  ep.agent = models.kind;
  ep.seed = seed;

  // for each controller: its own model (shared read-only until an event rewrites its C, then
  // copied), its own beliefs; one RNG per episode
  const std::size_t n = models.controllers.size();
  std::vector<const ControllerModel*> controllers(n);
  std::vector<std::optional<ControllerModel>> rewritten(n);
  for (std::size_t i = 0; i < n; ++i) controllers[i] = &models.controllers[i];
  std::vector<core::AgentBeliefs> beliefs(n);
  const core::AgentOptions agent_options = MakeAgentOptions(scenario.agent);
  core::Rng rng(seed);
  // the observation faults draw from their own streams; off, the agents see the truth
  const bool perturb =
      scenario.faults.observation_noise > 0 || scenario.faults.dropped_observations > 0;
  ObservationFaultStreams fault_streams(seed);
  ObservationFaultCounts fault_counts;
  const int num_points = static_cast<int>(scenario.grid.points.size());

  world.Reset(c, seed);
  std::vector<int> targets = c.targets;
  AppendRoutes(world.Observe(), &ep.object_routes);
  ep.success = world.IsSuccess(targets);

  // an object no Move can reach ends the episode; two failed grasps in a row are a cause
  std::optional<std::string> lost = world.LostObject();
  int failed_grasps_in_a_row = 0;
  for (int tau = 0; tau < c.T && !ep.success && !lost; ++tau) {
    world.BeginTimestep(tau);
    lost = world.LostObject();
    if (lost) break;
    // events of this timestep, in file order
    for (const Event& e : c.events) {
      if (e.at != tau) continue;
      if (e.kind == EventKind::kSetTarget) {
        targets[static_cast<std::size_t>(e.object)] = e.point;
        for (std::size_t i = 0; i < n; ++i) {
          if (!rewritten[i]) rewritten[i] = models.controllers[i];
          SetTargets(scenario, targets, &*rewritten[i]);
          controllers[i] = &*rewritten[i];
        }
      } else {
        world.SetPosture(e.robot, e.posture);
      }
    }
    // sends rec's action and records its outcome, a failure, and where a placed object landed
    const auto send = [&](DecisionRecord& rec) {
      const WorldObservation before = world.Observe();
      const ActionResult outcome = world.Apply(rec.action);
      CheckDeadline(options, start, tau);
      rec.outcome = outcome.outcome;
      rec.outcome_text = outcome.text;
      if (outcome.outcome == Outcome::kFailed) ++ep.failures;
      const bool at_object = std::find(before.objects.begin(), before.objects.end(),
                                       std::optional<int>(rec.action.point)) !=
                             before.objects.end();
      const bool grasped_nothing = outcome.outcome == Outcome::kMoved ||
                                   outcome.outcome == Outcome::kFailed ||
                                   outcome.outcome == Outcome::kInfeasible;
      failed_grasps_in_a_row = at_object && grasped_nothing ? failed_grasps_in_a_row + 1 : 0;
      lost = world.LostObject();
      if (outcome.outcome == Outcome::kPlaced && outcome.object >= 0) {
        // a copy: the observation is a temporary
        const std::optional<int> where =
            world.Observe().objects[static_cast<std::size_t>(outcome.object)];
        if (where) ep.placements.push_back(*where);
      }
    };
    if (optimal) {
      // the optimal agent plans from the true state and sends the plan's first move
      CheckDeadline(options, start, tau);
      const Clock::time_point t0 = Clock::now();
      const std::optional<DiscreteState> state = StateOfObservation(world.Observe());
      std::optional<std::vector<RobotAction>> plan;
      if (state) plan = ShortestPlan(scenario, *state, targets);
      DecisionRecord rec;
      rec.timestep = tau;
      rec.probability = 1.0;
      rec.latency_us = 1e6 * Seconds(Clock::now() - t0);
      rec.action = {0, -1};  // no plan from here (or off the grid): Stop
      if (plan && !plan->empty()) {
        rec.action = plan->front();
        rec.controller = rec.action.robot;
        rec.sent = true;
        send(rec);
      }
      result.decisions.push_back(rec);
    } else {
      // observe o_tau, then the controllers in order until one moves (algorithm1), or every
      // controller, each observing afresh after the moves before it (every_robot)
      const bool every_robot =
          models.kind == AgentKind::kBaselineEveryRobot ||
          (models.kind == AgentKind::kBaseline &&
           scenario.agent.baseline_schedule == BaselineSchedule::kEveryRobot);
      const auto observe = [&]() {
        const WorldObservation truth = world.Observe();
        return perturb ? PerturbObservation(truth, scenario.faults, num_points, &fault_streams,
                                            &fault_counts)
                       : truth;
      };
      WorldObservation obs = observe();
      bool moved = false;
      for (std::size_t i = 0; i < n; ++i) {
        CheckDeadline(options, start, tau);
        if (every_robot && moved) obs = observe();
        const ControllerModel& cm = *controllers[i];
        const core::Observation o = ToModelObservation(cm, obs);
        const Clock::time_point t0 = Clock::now();
        const core::Decision d = core::Decide(cm.model, agent_options, beliefs[i], o, rng);
        const double latency_us = 1e6 * Seconds(Clock::now() - t0);
        // its own choice forms its next prior (pymdp Agent.action)
        beliefs[i] = core::Remember(d, d.action);

        DecisionRecord rec;
        rec.timestep = tau;
        rec.controller = cm.controller;
        rec.action = cm.controls[static_cast<std::size_t>(d.action[0])];
        rec.probability = d.policies.action_marginals[0](d.action[0]);
        rec.G = d.policies.first_action_best_G(static_cast<Eigen::Index>(d.joint_action));
        rec.latency_us = latency_us;
        rec.sent = rec.action.robot == cm.controller && !rec.action.is_stop();
        if (rec.sent) send(rec);
        result.decisions.push_back(rec);
        if (rec.sent) {
          moved = true;
          if (!every_robot || lost) break;
        }
      }
    }
    AppendRoutes(world.Observe(), &ep.object_routes);
    ep.timesteps = tau + 1;
    ep.success = !lost && world.IsSuccess(targets);
  }
  ep.final_targets = targets;
  ep.failure_cause = CauseOfFailure(scenario, world, targets, ep.success, lost.has_value(),
                                    failed_grasps_in_a_row);
  if (lost) ep.failure_detail = *lost;
  const InjectedFaults injected = world.injected_faults();
  ep.slips = injected.slips;
  ep.disturbances = injected.disturbances;
  ep.noisy_observations = fault_counts.noisy;
  ep.dropped_observations = fault_counts.dropped;
  ep.sim_time_s = world.sim_time();
  ep.wall_time_s = Seconds(Clock::now() - start);
  return result;
}

std::string RouteText(const Scenario& scenario, const std::vector<int>& route) {
  std::string text;
  for (std::size_t i = 0; i < route.size(); ++i) {
    text += (i ? " -> " : "") + PointLabel(scenario.grid, route[i]);
  }
  return text;
}

std::string RoutesText(const Scenario& scenario, const std::vector<std::vector<int>>& routes) {
  if (scenario.objects.size() == 1) return routes.empty() ? "" : RouteText(scenario, routes[0]);
  std::string text;
  for (std::size_t o = 0; o < routes.size() && o < scenario.objects.size(); ++o) {
    text += (o ? "; " : "") + scenario.objects[o].name + ": " + RouteText(scenario, routes[o]);
  }
  return text;
}

std::string TargetsText(const Scenario& scenario, const std::vector<int>& targets) {
  if (scenario.objects.size() == 1) {
    return targets.empty() || targets[0] == kNoTarget ? ""
                                                      : PointLabel(scenario.grid, targets[0]);
  }
  std::string text;
  for (std::size_t o = 0; o < targets.size() && o < scenario.objects.size(); ++o) {
    if (targets[o] == kNoTarget) continue;
    text += (text.empty() ? "" : "; ") + scenario.objects[o].name + ": " +
            PointLabel(scenario.grid, targets[o]);
  }
  return text;
}

std::vector<std::vector<int>> ParseRoutesText(const Scenario& scenario, const std::string& text) {
  std::vector<std::vector<int>> routes(scenario.objects.size());
  if (text.empty()) return routes;
  const bool named = scenario.objects.size() != 1;
  std::size_t begin = 0;
  std::size_t object = 0;
  while (begin <= text.size()) {
    const std::size_t end = named ? std::min(text.find("; ", begin), text.size()) : text.size();
    std::string part = text.substr(begin, end - begin);
    if (named) {
      const std::size_t colon = part.find(": ");
      const std::string name = colon == std::string::npos ? part : part.substr(0, colon);
      const int o = FindObject(scenario, name);
      if (colon == std::string::npos || o < 0) {
        throw std::invalid_argument("expected OBJECT: route for each object, found '" + part +
                                    "'");
      }
      object = static_cast<std::size_t>(o);
      part = part.substr(colon + 2);
    }
    std::size_t at = 0;
    while (!part.empty() && at <= part.size()) {
      const std::size_t stop = std::min(part.find(" -> ", at), part.size());
      const std::string label = part.substr(at, stop - at);
      const int point = FindPoint(scenario.grid, label);
      if (point < 0) {
        throw std::invalid_argument("expected a point of the grid in the route, found '" + label +
                                    "'");
      }
      routes[object].push_back(point);
      at = stop + 4;
    }
    begin = end + 2;
  }
  return routes;
}

}  // namespace ecaif::scenarios
