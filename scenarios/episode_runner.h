#pragma once

// The episode runner: one episode of a case, an agent (scenarios/agent.h) and a world.
//
//   agent.Reset(case, seed); world.Reset(case, seed); observe o_0
//   for tau = 0 .. T-1:
//     world.BeginTimestep(tau)                              (faults between timesteps)
//     fire the case's events at tau (set_target changes the targets the agent is told;
//     set_posture goes to the world)
//     agent.Act(events and targets, cell)                   (the agent observes through the
//                                                           observation faults and sends)
//     stop when every object with a target rests released at it
//     (and end the episode as soon as an object is lost: World::LostObject)
//   agent.Finish(record)
//
// How the built-in agents act is theirs: the paper's Algorithm 1 (each controller in robot
// order, the first that moves itself sends) in scenarios/model_agent.h, the optimal reference
// in scenarios/optimal_agent.h.

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/agent.h"
#include "scenarios/model_agent.h"
#include "scenarios/scenario.h"
#include "scenarios/world.h"

namespace ecaif::scenarios {

// An episode and its decisions.
struct EpisodeResult {
  // The episode's summary.
  EpisodeRecord episode;
  // Every decision of the agent, in the order they were made.
  std::vector<DecisionRecord> decisions;
};

// Returns the outcome column of a decision: OutcomeName(outcome) when sent, else "not_sent".
std::string DecisionOutcomeName(const DecisionRecord& decision);

// Options of one episode that are not scenario data.
struct EpisodeOptions {
  // Wall-clock limit of the episode, s, >= 0; 0 (the default) sets none. RunEpisode checks it
  // before each decision and after each World::Apply, and throws EpisodeTimeout when the time
  // since the episode started exceeds it (a step in progress is not interrupted).
  double wall_time_limit_s = 0.0;
  // The episode's trial in its sequence (1-based; Agent::ResetTrial): the agent is reset with
  // it, and the world and the agent draw from TrialSeed(seed, trial). Default 1.
  int trial = 1;
};

// Returns the seed of trial `trial` (1-based) of the sequence of `seed`: `seed` itself for trial
// 1 (a run without trials is what it always was), MixSeed(seed, kTrialStream + trial) for the
// later ones, so that each trial meets its own draws of the world's randomness.
std::uint64_t TrialSeed(std::uint64_t seed, int trial);

// The stream of TrialSeed (scenarios/scenario_settings.h, MixSeed).
inline constexpr std::uint64_t kTrialStream = 0x747269616c730000ULL;

// Thrown by RunEpisode when an episode runs past EpisodeOptions::wall_time_limit_s. what() is
// e.g. "episode exceeded its wall-clock limit of 0.001 s at timestep 3".
class EpisodeTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Counts of the observation faults (FaultSettings::observation_noise, dropped_observations)
// applied by PerturbObservation.
struct ObservationFaultCounts {
  // Values that reported another grid point.
  int noisy = 0;
  // Values that went missing.
  int dropped = 0;
};

// The random streams of the observation faults, one per fault, each a std::mt19937_64 seeded
// from the episode seed and a constant of its own (MixSeed, scenarios/scenario_settings.h), so
// that turning one fault on does not change the draws of the other.
struct ObservationFaultStreams {
  // Draws of observation_noise (whether, and which other point) and of dropped_observations.
  std::mt19937_64 noise;
  std::mt19937_64 drop;
  // Seeds both streams from `seed`.
  explicit ObservationFaultStreams(std::uint64_t seed);
};

// Returns what the agents observe of `truth` under the observation faults of `faults` for a
// grid of `num_points` points: each hand and object value (postures are always known) is first
// replaced with probability observation_noise by a uniformly drawn other grid point (a value
// that is std::nullopt stays so; with one point there is no other), then dropped (std::nullopt,
// which ToModelObservation turns into core::kMissingObservation) with probability
// dropped_observations. Every value takes two draws from streams->noise and one from
// streams->drop whatever the settings and the values, so the draws of one observation never
// depend on anything but the count of observations before it. Adds what it did to `counts`
// when not null. With both probabilities 0 it returns a copy of `truth` (the draws are taken
// all the same; RunEpisode does not call it then).
WorldObservation PerturbObservation(const WorldObservation& truth, const FaultSettings& faults,
                                    int num_points, ObservationFaultStreams* streams,
                                    ObservationFaultCounts* counts);

// Runs one episode of case `c` in `world` (which it resets with TrialSeed(seed,
// options.trial)) with `agent` (ResetTrial with that seed and options.trial first); the record
// carries `seed` and the trial. World::BeginTimestep is called at the start of every timestep. The
// agent sees each observation through PerturbObservation (scenario.faults, streams seeded from
// `seed`) unless it sees the true state, while the episode record (route, placements, success)
// keeps the world's true observations. Throws EpisodeTimeout past options.wall_time_limit_s,
// and lets the agent's (AgentError) and the world's exceptions (WorldFault) through.
EpisodeResult RunEpisode(const Scenario& scenario, const Case& c, Agent& agent, std::uint64_t seed,
                         World& world, const EpisodeOptions& options = {});

// Runs one episode as above with a built-in agent made from `models` (MakeBuiltinAgent: a
// ModelAgent, or the OptimalAgent for kind kOptimal), named AgentKindName(models.kind). Throws
// std::invalid_argument when `models` has not one model per robot (none for kOptimal).
EpisodeResult RunEpisode(const Scenario& scenario, const Case& c, const CaseModels& models,
                         std::uint64_t seed, World& world, const EpisodeOptions& options = {});

// Returns one object's route as labels joined by " -> " (e.g. "P7 -> Int -> P5").
std::string RouteText(const Scenario& scenario, const std::vector<int>& route);

// Returns every object's route as episodes.csv writes it: RouteText of the one route when the
// scenario has one object, else "NAME: route" per object joined by "; " ("object: P7 -> P5;
// box2: P12 -> P10").
std::string RoutesText(const Scenario& scenario, const std::vector<std::vector<int>>& routes);

// Returns the inverse of RoutesText: one route per object. Throws std::invalid_argument naming
// the part that is not a route of the scenario's objects and points.
std::vector<std::vector<int>> ParseRoutesText(const Scenario& scenario, const std::string& text);

// Returns the targets as episodes.csv writes them: the label of the one object's target ("P5")
// when the scenario has one object, else "NAME: label" per object with a target joined by "; "
// ("object: P5; box2: P12").
std::string TargetsText(const Scenario& scenario, const std::vector<int>& targets);

}  // namespace ecaif::scenarios
