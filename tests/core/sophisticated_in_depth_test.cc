// Sophisticated inference in depth (core/sophisticated.h): a hand-computed two-state tree with
// a window, pymdp.legacy's mode at gamma 1 with an absolute threshold, and the T-maze, where
// searching the outcomes sends the agent to the cue first.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/agent.h"
#include "core/sophisticated.h"
#include "io/model_file.h"
#include "tests/core/expect_near.h"

namespace ecaif::core {
namespace {

using test::ExpectNear;

// A two-state world, hand-computed: action 0 stays, action 1 switches, A is the identity and
// C = [0, 2], so from a one-hot belief every node's one-step G is lp[o] + iota, lp the
// log-preferences and iota = log(1 + exp(-16)) the information gain of a one-hot belief
// (pymdp's spm_MDP_G adds exp(-16) inside the log). The searched beliefs stay one-hot up to
// 1e-32, which changes no G by more than 1e-30.
struct TwoStates {
  GenerativeModel model;
  double lp0 = 0.0;  // log softmax(C)[0]
  double lp1 = 0.0;
  double iota = std::log1p(std::exp(-16.0));

  TwoStates() {
    model.num_states = {2};
    model.num_obs = {2};
    model.A = {ToSparse(Eigen::Matrix2d::Identity())};
    Eigen::Matrix2d swap;
    swap << 0.0, 1.0, 1.0, 0.0;
    model.B = {{ToSparse(Eigen::Matrix2d::Identity()), ToSparse(swap)}};
    model.C = {Eigen::Vector2d(0.0, 2.0)};
    model.D = {Eigen::Vector2d(0.5, 0.5)};
    ValidateModel(model);
    lp0 = std::log(1.0 / (1.0 + std::exp(2.0)));
    lp1 = std::log(std::exp(2.0) / (1.0 + std::exp(2.0)));
  }

  // Returns q . g with q = softmax(gamma g), for a node whose two policies score g0 and g1.
  static double Value(double gamma, double g0, double g1) {
    const double w0 = 1.0 / (1.0 + std::exp(gamma * (g1 - g0)));
    return w0 * g0 + (1.0 - w0) * g1;
  }
};

TEST(SophisticatedInDepthTest, HandComputedTreeWithAWindow) {
  const TwoStates w;
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticated;
  options.gamma = 1.0;
  options.si.horizon = 3;
  options.si.window = 4.0;
  const Belief start = {Eigen::Vector2d(1.0, 0.0)};
  // from state 0 staying scores lp0 + iota, switching lp1 + iota; at gamma 1 staying's q is
  // e^-2 = 0.135 times switching's, below 1/4: staying is pruned, at the root and in state 1
  // alike (where switching is the move away from the preferred outcome)
  const double stay = w.lp0 + w.iota;
  const double move = w.lp1 + w.iota;
  // state 1 at depth 2 (the last level): stay scores lp1 + iota, switch lp0 + iota
  const double leaf = TwoStates::Value(1.0, move, stay);
  // state 1 at depth 1: stay searched (to state 1 again), switch pruned
  const double middle = TwoStates::Value(1.0, move + leaf, stay - 512.0);
  const Eigen::Vector2d expected_G(stay - 512.0, move + middle);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference" : "fast");
    options.si.reference = reference;
    const PolicyPosterior posterior = InferPoliciesSophisticated(w.model, start, options);
    ExpectNear(posterior.G, expected_G, "G", 1e-12);
    const double q0 = 1.0 / (1.0 + std::exp(expected_G[1] - expected_G[0]));
    ExpectNear(posterior.q_pi, Eigen::Vector2d(q0, 1.0 - q0), "q_pi", 1e-12);
    EXPECT_EQ(posterior.nodes_evaluated, 3u);
  }

  // a window of 10 keeps both branches at every node: 1 + 2 + 4 nodes
  options.si.window = 10.0;
  options.si.reference = false;
  const double leaf0 = TwoStates::Value(1.0, stay, move);
  const double leaf1 = TwoStates::Value(1.0, move, stay);
  const double middle0 = TwoStates::Value(1.0, stay + leaf0, move + leaf1);
  const double middle1 = TwoStates::Value(1.0, move + leaf1, stay + leaf0);
  const PolicyPosterior wide = InferPoliciesSophisticated(w.model, start, options);
  ExpectNear(wide.G, Eigen::Vector2d(stay + middle0, move + middle1), "G", 1e-12);
  // the two depth-1 beliefs are searched once each, so are the two depth-2 ones
  EXPECT_EQ(wide.nodes_evaluated, 5u);
  EXPECT_EQ(wide.memo_hits, 2u);
}

TEST(SophisticatedInDepthTest, PymdpModeRunsAtGammaOneWithAnAbsoluteThreshold) {
  const TwoStates w;
  PlannerOptions options;
  options.kind = PlannerKind::kSophisticatedPymdp;
  options.gamma = 16.0;  // not used by pymdp's search
  options.si.horizon = 2;
  const Belief start = {Eigen::Vector2d(1.0, 0.0)};
  // at gamma 1 staying's q is 1 / (1 + e^2) = 0.119 >= 1/16: both policies are searched
  const double stay = w.lp0 + w.iota;
  const double move = w.lp1 + w.iota;
  const Eigen::Vector2d expected_G(stay + TwoStates::Value(1.0, stay, move),
                                   move + TwoStates::Value(1.0, move, stay));
  const PolicyPosterior posterior = InferPoliciesSophisticated(w.model, start, options);
  ExpectNear(posterior.G, expected_G, "G", 1e-12);
  const double q0 = 1.0 / (1.0 + std::exp(expected_G[1] - expected_G[0]));
  ExpectNear(posterior.q_pi, Eigen::Vector2d(q0, 1.0 - q0), "q_pi", 1e-12);
  // at the agent's gamma 16 the search in depth prunes staying (q e^-32 times switching's)
  options.kind = PlannerKind::kSophisticated;
  const PolicyPosterior in_depth = InferPoliciesSophisticated(w.model, start, options);
  EXPECT_NEAR(in_depth.G[0], stay - 512.0, 1e-12);
  EXPECT_NEAR(in_depth.G[1], move + TwoStates::Value(16.0, move, stay), 1e-12);
}
// pymdp's T-maze (tests/testdata/pymdp/tmaze_L2.json: locations centre, left arm, right arm,
// cue; the rewarding arm pays 98% of the time) made epistemic in SPM's way: an arm, once
// entered, is never left, and visiting the cue costs a little (C of the location modality -0.5
// there). The one-step planner then prefers an arm (its reward observation also informs about
// the context, and nothing after it is seen), while sophisticated inference at si_horizon >= 2
// sees that after the cue it can choose the rewarding arm: it goes to the cue, then to that arm.
// (In the file's own T-maze, with arms one can leave and a free cue, the cue's information gain
// ln 2 beats an arm's, and even the one-step planner visits it first.)
TEST(SophisticatedTMazeTest, VisitsTheCueBeforeTheArmsWhereTheOneStepPlannerDoesNot) {
  io::ModelFile file = io::LoadModelFile("tests/testdata/pymdp/tmaze_L2.json");
  GenerativeModel model = file.model;
  constexpr int kCentre = 0;
  constexpr int kCue = 3;
  for (int u = 0; u < 4; ++u) {
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(4, 4);
    for (int from = 0; from < 4; ++from) b(from == 1 || from == 2 ? from : u, from) = 1.0;
    model.B[0][static_cast<std::size_t>(u)] = ToSparse(b);
  }
  model.C[0][kCue] = -0.5;
  ValidateModel(model);

  // runs up to three steps from the centre in context `context`, each observation the
  // likeliest outcome of the true state, and returns the locations chosen until an arm
  const auto run = [&](const GenerativeModel& world, const AgentOptions& options, int context) {
    std::vector<int> visited;
    AgentBeliefs beliefs;
    Rng rng(0);
    int location = kCentre;
    for (int t = 0; t < 3; ++t) {
      const auto state = static_cast<Eigen::Index>(location) * 2 + context;
      Observation obs;
      for (const SparseMatrix& a : world.A) {
        Eigen::Index best = 0;
        Eigen::VectorXd column = Eigen::VectorXd(a.col(state));
        column.maxCoeff(&best);
        obs.push_back(static_cast<int>(best));
      }
      const Decision decision = Decide(world, options, beliefs, obs, rng);
      location = decision.action[0];
      visited.push_back(location);
      beliefs = Remember(decision, decision.action);
      if (location == 1 || location == 2) break;  // an arm is never left
    }
    return visited;
  };

  for (int context = 0; context < 2; ++context) {
    SCOPED_TRACE("context " + std::to_string(context));
    const int rewarding_arm = 1 + context;
    AgentOptions classic = file.options;
    classic.planner.kind = PlannerKind::kEnumerate;
    classic.planner.policy_len = 1;
    const std::vector<int> greedy = run(model, classic, context);
    ASSERT_FALSE(greedy.empty());
    EXPECT_TRUE(greedy.front() == 1 || greedy.front() == 2) << "first move " << greedy.front();
    // in the file's own T-maze the one-step planner goes to the cue first as well
    EXPECT_EQ(run(file.model, classic, context).front(), kCue);

    for (PlannerKind kind : {PlannerKind::kSophisticatedPymdp, PlannerKind::kSophisticated}) {
      for (int horizon : {2, 3}) {
        SCOPED_TRACE(PlannerName(kind) + ", si_horizon " + std::to_string(horizon));
        AgentOptions si = classic;
        si.planner.kind = kind;
        si.planner.si.horizon = horizon;
        // at gamma 16 the cue's one-step q is e^(-16 * 0.4) = 1/600 of an arm's: the search in
        // depth keeps it only with a window wider than that (with the default 16 it goes to an
        // arm at once, as the one-step planner does)
        si.planner.si.window = 1e3;
        const std::vector<int> visited = run(model, si, context);
        EXPECT_EQ(visited, (std::vector<int>{kCue, rewarding_arm}));
      }
    }
  }
}

}  // namespace
}  // namespace ecaif::core
