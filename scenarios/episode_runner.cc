#include "scenarios/episode_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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
    case FailureCause::kAgentError:
      return "agent_error";
  }
  return "unknown";
}

std::uint64_t TrialSeed(std::uint64_t seed, int trial) {
  if (trial < 1)
    throw std::invalid_argument("TrialSeed: expected a trial >= 1, found " + std::to_string(trial));
  return trial == 1 ? seed : MixSeed(seed, kTrialStream + static_cast<std::uint64_t>(trial));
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

std::string DecisionOutcomeName(const DecisionRecord& decision) {
  return decision.sent ? OutcomeName(decision.outcome) : "not_sent";
}

namespace {

// The cell as the runner shows it to the agent: observations through the faults, actions sent
// to the world and recorded with their outcomes.
class EpisodeCell final : public AgentCell {
 public:
  EpisodeCell(const Scenario& scenario, World& world, bool sees_truth,
              const EpisodeOptions& options, Clock::time_point start, std::uint64_t seed,
              EpisodeResult* result)
      : scenario_(scenario),
        world_(world),
        perturb_(!sees_truth && (scenario.faults.observation_noise > 0 ||
                                 scenario.faults.dropped_observations > 0)),
        options_(options),
        start_(start),
        streams_(seed),
        result_(result) {}

  WorldObservation Observe() override {
    CheckDeadline(options_, start_, timestep);
    WorldObservation truth = world_.Observe();
    if (!perturb_) return truth;
    return PerturbObservation(truth, scenario_.faults,
                              static_cast<int>(scenario_.grid.points.size()), &streams_, &counts);
  }

  // sends rec's action and records its outcome, a failure, and where a placed object landed
  ActionResult Send(DecisionRecord rec) override {
    const RobotAction& action = rec.action;
    if (action.robot < 0 || action.robot >= static_cast<int>(scenario_.robots.size()) ||
        action.is_stop() || action.point >= static_cast<int>(scenario_.grid.points.size())) {
      throw std::invalid_argument("AgentCell::Send: expected a Move of a robot of the scenario");
    }
    CheckDeadline(options_, start_, timestep);
    const WorldObservation before = world_.Observe();
    ActionResult outcome = world_.Apply(action);
    CheckDeadline(options_, start_, timestep);
    rec.sent = true;
    rec.outcome = outcome.outcome;
    rec.outcome_text = outcome.text;
    EpisodeRecord& ep = result_->episode;
    if (outcome.outcome == Outcome::kFailed) ++ep.failures;
    const bool at_object = std::find(before.objects.begin(), before.objects.end(),
                                     std::optional<int>(action.point)) != before.objects.end();
    const bool grasped_nothing = outcome.outcome == Outcome::kMoved ||
                                 outcome.outcome == Outcome::kFailed ||
                                 outcome.outcome == Outcome::kInfeasible;
    failed_grasps_in_a_row = at_object && grasped_nothing ? failed_grasps_in_a_row + 1 : 0;
    lost = world_.LostObject();
    if (outcome.outcome == Outcome::kPlaced && outcome.object >= 0) {
      // a copy: the observation is a temporary
      const std::optional<int> where =
          world_.Observe().objects[static_cast<std::size_t>(outcome.object)];
      if (where) ep.placements.push_back(*where);
    }
    result_->decisions.push_back(std::move(rec));
    return outcome;
  }

  void Record(DecisionRecord rec) override {
    CheckDeadline(options_, start_, timestep);
    rec.sent = false;
    result_->decisions.push_back(std::move(rec));
  }

  bool episode_over() const override { return lost.has_value(); }

  // the timestep being played (for the deadline's message)
  int timestep = 0;
  // an object no Move can reach (World::LostObject) after the last send or timestep start
  std::optional<std::string> lost;
  // sent moves in a row to an object's point that grasped nothing
  int failed_grasps_in_a_row = 0;
  // the observation faults applied so far
  ObservationFaultCounts counts;

 private:
  const Scenario& scenario_;
  World& world_;
  const bool perturb_;
  const EpisodeOptions& options_;
  const Clock::time_point start_;
  ObservationFaultStreams streams_;
  EpisodeResult* result_;
};

}  // namespace

EpisodeResult RunEpisode(const Scenario& scenario, const Case& c, Agent& agent, std::uint64_t seed,
                         World& world, const EpisodeOptions& options) {
  const Clock::time_point start = Clock::now();
  EpisodeResult result;
  EpisodeRecord& ep = result.episode;
  ep.case_name = c.name;
  ep.agent = agent.name();
  ep.seed = seed;
  ep.trial = options.trial;
  const std::uint64_t episode_seed = TrialSeed(seed, options.trial);

  agent.ResetTrial(c, episode_seed, options.trial);
  world.Reset(c, episode_seed);
  EpisodeCell cell(scenario, world, agent.sees_true_state(), options, start, episode_seed, &result);
  std::vector<int> targets = c.targets;
  AppendRoutes(world.Observe(), &ep.object_routes);
  ep.success = world.IsSuccess(targets);

  // an object no Move can reach ends the episode; two failed grasps in a row are a cause
  cell.lost = world.LostObject();
  for (int tau = 0; tau < c.T && !ep.success && !cell.lost; ++tau) {
    cell.timestep = tau;
    world.BeginTimestep(tau);
    cell.lost = world.LostObject();
    if (cell.lost) break;
    // events of this timestep, in file order
    TimestepStart timestep_start;
    timestep_start.timestep = tau;
    for (const Event& e : c.events) {
      if (e.at != tau) continue;
      timestep_start.events.push_back(e);
      if (e.kind == EventKind::kSetTarget) {
        targets[static_cast<std::size_t>(e.object)] = e.point;
      } else {
        world.SetPosture(e.robot, e.posture);
      }
    }
    timestep_start.targets = targets;
    agent.Act(timestep_start, cell);
    AppendRoutes(world.Observe(), &ep.object_routes);
    ep.timesteps = tau + 1;
    ep.success = !cell.lost && world.IsSuccess(targets);
  }
  ep.final_targets = targets;
  ep.failure_cause = CauseOfFailure(scenario, world, targets, ep.success, cell.lost.has_value(),
                                    cell.failed_grasps_in_a_row);
  if (cell.lost) ep.failure_detail = *cell.lost;
  const InjectedFaults injected = world.injected_faults();
  ep.slips = injected.slips;
  ep.disturbances = injected.disturbances;
  ep.noisy_observations = cell.counts.noisy;
  ep.dropped_observations = cell.counts.dropped;
  ep.sim_time_s = world.sim_time();
  ep.wall_time_s = Seconds(Clock::now() - start);
  agent.Finish(ep);
  return result;
}

EpisodeResult RunEpisode(const Scenario& scenario, const Case& c, const CaseModels& models,
                         std::uint64_t seed, World& world, const EpisodeOptions& options) {
  const std::unique_ptr<Agent> agent = MakeBuiltinAgent(scenario, c, models);
  return RunEpisode(scenario, c, *agent, seed, world, options);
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
    return targets.empty() || targets[0] == kNoTarget ? "" : PointLabel(scenario.grid, targets[0]);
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
        throw std::invalid_argument("expected OBJECT: route for each object, found '" + part + "'");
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
