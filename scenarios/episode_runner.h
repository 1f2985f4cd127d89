#pragma once

// The episode runner: the paper's Algorithm 1 against a World.
//
//   for each controller: create its generative model       (BuildCaseModels, reused by episodes)
//   observe o_0
//   for tau = 0 .. T-1:
//     fire the case's events at tau (set_target rewrites every model's C; set_posture goes to
//     the world)
//     for each controller in robot order:
//       infer states, infer policies, choose an action     (core::Decide)
//       if the action moves this controller: send it to the world and break
//       (Stop, or a move of another robot, sends nothing: the loop goes on)
//     (if nothing was sent, the timestep passes with no motion)
//     stop when the object rests released at the target
//
// Beliefs: every controller carries its own core::AgentBeliefs (pymdp: one Agent per robot).
// After each of its decisions it remembers its posterior and the action it chose itself (the
// action whose B forms its next prior, as in pymdp's infer_states); when another controller's
// action is what happened, the next observation reveals it. A controller that did not decide at
// a timestep (the loop broke before its turn) keeps its beliefs from its last decision.
// docs/method.md discusses what this means when a prediction is wrong.

#include <cstdint>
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
  // controllers[r]: the model of robot r (EC-AIF: identical copies; baseline: r's own model).
  std::vector<ControllerModel> controllers;
};

// Builds the models of every robot of the scenario for case `c`.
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

// One episode.
struct EpisodeRecord {
  // The case, the agent kind and the seed the episode ran with.
  std::string case_name;
  AgentKind agent = AgentKind::kEcaif;
  std::uint64_t seed = 0;
  // The object rests at the (current) target, released, within T timesteps.
  bool success = false;
  // Timesteps run: tau + 1 of the timestep after which success was observed, T without success,
  // 0 when the object starts at the target.
  int timesteps = 0;
  // World simulated time (0 in the symbolic world) and wall time of the episode, seconds.
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  // Number of sent actions whose outcome was kFailed.
  int failures = 0;
  // Grid indices of object 0: where it started, then every different point it was observed at
  // after a timestep (consecutive repeats dropped), e.g. P7, Int, P5 for S1b.
  std::vector<int> object_route;
  // Grid index of the object after every kPlaced outcome, in order (the heatmap counts).
  std::vector<int> placements;
  // The target at the end of the episode (after set_target events).
  int final_target = 0;
};

// An episode and its decisions.
struct EpisodeResult {
  // The episode's summary.
  EpisodeRecord episode;
  // Every decision of every controller, in the order they were made.
  std::vector<DecisionRecord> decisions;
};

// Runs one episode of case `c` in `world` (which it resets with `seed`) with `models` (left
// unchanged: a set_target event rewrites the C of an episode-local copy) and one core::Rng
// seeded with `seed` for every draw of the episode.
// Throws std::invalid_argument when `models` has not one model per robot.
EpisodeResult RunEpisode(const Scenario& scenario, const Case& c, const CaseModels& models,
                         std::uint64_t seed, World& world);

// Returns the object's route as labels joined by " -> " (e.g. "P7 -> Int -> P5").
std::string RouteText(const Scenario& scenario, const std::vector<int>& route);

}  // namespace ecaif::scenarios
