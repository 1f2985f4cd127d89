#pragma once

// One agent decision: infer states, infer policies, select an action (pymdp Agent's
// infer_states / infer_policies / sample_action), as a pure function over explicit state.

#include <optional>

#include "core/action_selection.h"
#include "core/inference.h"
#include "core/learning.h"
#include "core/planner.h"

namespace ecaif::core {

struct AgentOptions {
  PlannerOptions planner;
  InferenceOptions inference;
  SelectionMode selection = SelectionMode::kDeterministic;
  // Action precision for stochastic selection (pymdp alpha).
  double alpha = 16.0;
  // Deterministic selection treats marginals within this of the maximum as tied and takes the
  // first (see ArgMaxFirst). 0 is pymdp's exact argmax.
  double tie_tolerance = 0.0;
  // Parameter learning (core/learning.h, core/learning_agent.h); Decide itself learns nothing.
  LearningOptions learning;
};

// What an agent carries from one decision to the next (like a Drake Context): the last
// posterior and the action taken after it. Empty at the start of an episode.
struct AgentBeliefs {
  std::optional<Belief> qs;
  std::optional<Action> last_action;
};

// Returns the empirical prior for the next observation: D at the start of an episode, else the
// last posterior propagated through B under the last action.
Belief EmpiricalPrior(const GenerativeModel& model, const AgentBeliefs& beliefs);

// Everything one decision computed.
struct Decision {
  Belief prior;
  Belief qs;
  PolicyPosterior policies;
  std::vector<Eigen::VectorXd> action_probabilities;
  Action action;
  // Flat joint index of `action` (JointAction order).
  std::size_t joint_action = 0;
};

// Runs one decision on `obs` and returns it; the caller stores qs and action into its
// AgentBeliefs (see Remember). Draws from `rng` only in stochastic mode. With a sophisticated
// planner kind (options.planner.kind, e.g. a model file's agent.sophisticated), the policies
// come from sophisticated inference (core/sophisticated.h), whose searched outcomes are inferred
// with options.inference.
Decision Decide(const GenerativeModel& model, const AgentOptions& options,
                const AgentBeliefs& beliefs, const Observation& obs, Rng& rng);

// Completes `decision`, whose qs is set, with the second half of a decision: the policy posterior
// (InferPolicies; sophisticated inference infers outcomes with options.inference), the action
// probabilities, the chosen action and its joint index. Decide and the learning agent
// (core/learning_agent.h) both end with it. Draws from `rng` only in stochastic mode.
void ChooseAction(const GenerativeModel& model, const AgentOptions& options, Rng& rng,
                  Decision* decision);

// Returns the beliefs after `decision` with `taken` as the action actually applied (usually
// decision.action).
AgentBeliefs Remember(const Decision& decision, const Action& taken);

}  // namespace ecaif::core
