#pragma once

// The episode runner: the paper's Algorithm 1 against a World.
//
//   for each controller: create its generative model       (BuildCaseModels, reused by episodes)
//   observe o_0
//   for tau = 0 .. T-1:
//     world.BeginTimestep(tau)                              (faults between timesteps)
//     fire the case's events at tau (set_target rewrites every model's C; set_posture goes to
//     the world)
//     observe o_tau; the agents see it through the observation faults (PerturbObservation)
//     for each controller in robot order:
//       infer states, infer policies, choose an action     (core::Decide)
//       if the action moves this controller: send it to the world and break
//       (Stop, or a move of another robot, sends nothing: the loop goes on)
//     (if nothing was sent, the timestep passes with no motion)
//     stop when every object with a target rests released at it
//     (and end the episode as soon as an object is lost: World::LostObject)
//
// The agent-centric baseline on the every_robot schedule (AgentKind::kBaselineEveryRobot, or
// kBaseline with agent.baseline_schedule every_robot) asks every controller each timestep and
// applies each move, in robot order; a controller after a move observes the world afresh.
// The optimal agent (AgentKind::kOptimal, scenarios/optimal_agent.h) has no models: each
// timestep it plans from the world's true observation, after the events, and sends the first
// move of a shortest plan (a decision row with probability 1 and G 0; Stop when no plan exists).
//
// Beliefs: every controller carries its own core::AgentBeliefs (pymdp: one Agent per robot).
// After each of its decisions it remembers its posterior and the action it chose itself (the
// action whose B forms its next prior, as in pymdp's infer_states); when another controller's
// action is what happened, the next observation reveals it. A controller that did not decide at
// a timestep (the loop broke before its turn) keeps its beliefs from its last decision.
// docs/method.md discusses what this means when a prediction is wrong.

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"
#include "scenarios/world.h"

namespace ecaif::scenarios {

// The models of every controller for one case and agent kind; build once, reuse across seeds.
struct CaseModels {
  // The blanket every model draws.
  AgentKind kind = AgentKind::kEcaif;
  // controllers[r]: the model of robot r (EC-AIF: identical copies; baseline: r's own model);
  // empty for the optimal agent.
  std::vector<ControllerModel> controllers;
};

// Builds the models of every robot of the scenario for case `c` (none for kOptimal).
CaseModels BuildCaseModels(const Scenario& scenario, const Case& c, AgentKind kind);

// One decision of one controller.
struct DecisionRecord {
  // Timestep tau, 0-based.
  int timestep = 0;
  // Robot index of the deciding controller.
  int controller = 0;
  // The chosen action (ActionName writes it).
  RobotAction action;
  // True when the action was sent to the world (it moves this controller).
  bool sent = false;
  // Posterior probability of the chosen action: the summed q(pi) of the policies that start
  // with it (its action marginal).
  double probability = 0.0;
  // Best G (pymdp's sign: utility + information gain, higher is better) of the policies that
  // start with the chosen action (PolicyPosterior::first_action_best_G).
  double G = 0.0;
  // Wall time of the decision (state inference, policy inference, selection), microseconds.
  double latency_us = 0.0;
  // The world's outcome when sent; when not sent, no outcome (outcome_name "not_sent").
  Outcome outcome = Outcome::kNothing;
  std::string outcome_text;
};

// Returns the outcome column of a decision: OutcomeName(outcome) when sent, else "not_sent".
std::string DecisionOutcomeName(const DecisionRecord& decision);

// Why an episode did not succeed (episodes.csv failure_cause; docs/method.md, "Faults and
// recovery").
enum class FailureCause {
  kNone,                   // "none": the episode succeeded
  kObjectLost,             // "object_lost": an object no Move can reach (World::LostObject);
                           // the episode ended at once
  kFalseSuccess,           // "false_success": T ran out while the world's observation showed
                           // every target met, but the world did not count it (a physical
                           // world's object seen at its target outside success_tolerance, or
                           // not at rest)
  kGraspFailedRepeatedly,  // "grasp_failed_repeatedly": T ran out after at least two sent
                           // moves in a row to the point where an object lay that grasped
                           // nothing (outcome moved, failed or infeasible)
  kTimeout,                // "timeout": T ran out otherwise
  kError,                  // "error": the episode threw (a WorldFault, the wall-clock limit);
                           // set by the batch, never by RunEpisode
};

// Returns the name of a cause as episodes.csv writes it ("none", "object_lost", ...).
const char* FailureCauseName(FailureCause cause);

// Every cause, in the order of the enum (summary.csv's cause columns, the cause figure).
inline constexpr FailureCause kAllFailureCauses[] = {
    FailureCause::kNone,    FailureCause::kObjectLost,
    FailureCause::kFalseSuccess, FailureCause::kGraspFailedRepeatedly,
    FailureCause::kTimeout, FailureCause::kError};

// One episode.
struct EpisodeRecord {
  // The case, the agent kind and the seed the episode ran with.
  std::string case_name;
  AgentKind agent = AgentKind::kEcaif;
  std::uint64_t seed = 0;
  // Every object with a (current) target rests at it, released, within T timesteps.
  bool success = false;
  // Timesteps run: tau + 1 of the timestep after which success was observed, T without success,
  // 0 when the object starts at the target.
  int timesteps = 0;
  // World simulated time (0 in the symbolic world) and wall time of the episode, seconds.
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  // Number of sent actions whose outcome was kFailed.
  int failures = 0;
  // Why the episode did not succeed (kNone when it did), and for kObjectLost the world's
  // sentence on where the object went (World::LostObject).
  FailureCause failure_cause = FailureCause::kNone;
  std::string failure_detail;
  // Injected faults (scenario `faults`): grasp slips and disturbances (World::injected_faults),
  // observed values that reported another point, and observed values that went missing; all 0
  // with faults off.
  int slips = 0;
  int disturbances = 0;
  int noisy_observations = 0;
  int dropped_observations = 0;
  // object_routes[i]: grid indices of object i, where it started, then every different point
  // it was observed at after a timestep (consecutive repeats dropped), e.g. P7, Int, P5 for
  // S1b. One route per object.
  std::vector<std::vector<int>> object_routes;
  // Grid index of the placed object after every kPlaced outcome, in order (the heatmap counts).
  std::vector<int> placements;
  // The targets at the end of the episode (after set_target events), one per object,
  // kNoTarget where none.
  std::vector<int> final_targets;
};

// An episode and its decisions.
struct EpisodeResult {
  // The episode's summary.
  EpisodeRecord episode;
  // Every decision of every controller, in the order they were made.
  std::vector<DecisionRecord> decisions;
};

// Options of one episode that are not scenario data.
struct EpisodeOptions {
  // Wall-clock limit of the episode, s, >= 0; 0 (the default) sets none. RunEpisode checks it
  // before each decision and after each World::Apply, and throws EpisodeTimeout when the time
  // since the episode started exceeds it (a step in progress is not interrupted).
  double wall_time_limit_s = 0.0;
};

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
// from the episode seed and a constant of its own (MixSeed, scenarios/scenario.h), so that
// turning one fault on does not change the draws of the other.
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

// Runs one episode of case `c` in `world` (which it resets with `seed`) with `models` (left
// unchanged: a set_target event rewrites the C of an episode-local copy) and one core::Rng
// seeded with `seed` for the agents' draws. World::BeginTimestep is called at the start of every
// timestep. The agents see each observation through PerturbObservation (scenario.faults, streams
// seeded from `seed`), while the episode record (route, placements, success) keeps the world's
// true observations. Throws std::invalid_argument when `models` has not one model per robot,
// EpisodeTimeout past options.wall_time_limit_s, and lets the world's exceptions (WorldFault)
// through.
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
