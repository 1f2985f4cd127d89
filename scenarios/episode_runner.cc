#include "scenarios/episode_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/agent.h"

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

void AppendRoute(const WorldObservation& obs, std::vector<int>* route) {
  if (obs.objects.empty() || !obs.objects[0]) return;
  if (route->empty() || route->back() != *obs.objects[0]) route->push_back(*obs.objects[0]);
}

}  // namespace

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
  for (std::optional<int>& object : seen.objects) {
    object = PerturbValue(object, faults, num_points, streams, counts);
  }
  return seen;
}

CaseModels BuildCaseModels(const Scenario& scenario, const Case& c, AgentKind kind) {
  CaseModels models;
  models.kind = kind;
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
  if (models.controllers.size() != scenario.robots.size()) {
    throw std::invalid_argument("RunEpisode: expected one model per robot (" +
                                std::to_string(scenario.robots.size()) + "), found " +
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
  int target = c.target;
  AppendRoute(world.Observe(), &ep.object_route);
  ep.success = world.IsSuccess(target);

  for (int tau = 0; tau < c.T && !ep.success; ++tau) {
    world.BeginTimestep(tau);
    // events of this timestep, in file order
    for (const Event& e : c.events) {
      if (e.at != tau) continue;
      if (e.kind == EventKind::kSetTarget) {
        target = e.point;
        for (std::size_t i = 0; i < n; ++i) {
          if (!rewritten[i]) rewritten[i] = models.controllers[i];
          SetTarget(scenario, target, &*rewritten[i]);
          controllers[i] = &*rewritten[i];
        }
      } else {
        world.SetPosture(e.robot, e.posture);
      }
    }
    // observe o_tau, then the controllers in order until one moves
    const WorldObservation truth = world.Observe();
    const WorldObservation obs = perturb ? PerturbObservation(truth, scenario.faults, num_points,
                                                              &fault_streams, &fault_counts)
                                         : truth;
    for (std::size_t i = 0; i < n; ++i) {
      CheckDeadline(options, start, tau);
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
      if (rec.sent) {
        const ActionResult outcome = world.Apply(rec.action);
        CheckDeadline(options, start, tau);
        rec.outcome = outcome.outcome;
        rec.outcome_text = outcome.text;
        if (outcome.outcome == Outcome::kFailed) ++ep.failures;
      }
      result.decisions.push_back(rec);
      if (rec.sent) {
        if (rec.outcome == Outcome::kPlaced) {
          const WorldObservation after = world.Observe();
          if (!after.objects.empty() && after.objects[0])
            ep.placements.push_back(*after.objects[0]);
        }
        break;
      }
    }
    AppendRoute(world.Observe(), &ep.object_route);
    ep.timesteps = tau + 1;
    ep.success = world.IsSuccess(target);
  }
  ep.final_target = target;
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

}  // namespace ecaif::scenarios
