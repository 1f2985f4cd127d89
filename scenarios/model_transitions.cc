// The B of one control of a model (model_transitions.h): the rules' transition from every joint
// state, and the unintended changes the models expect besides it (a move that fails, a carry
// that drops its object, a resting object becoming displaced). Split from model_builder.cc, which
// assembles the rest of a model.

#include "scenarios/model_transitions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/SparseCore>

#include "core/check.h"

namespace ecaif::scenarios::internal {
namespace {

// every point of `grid`, in grid order
std::vector<int> AllPoints(const Grid& grid) {
  std::vector<int> points(grid.points.size());
  for (std::size_t p = 0; p < points.size(); ++p) points[p] = static_cast<int>(p);
  return points;
}

// the x-y distance (metres) from `p` to the segment from `a` to `b`
double DistanceToSegment(const std::array<double, 2>& p, const std::array<double, 2>& a,
                         const std::array<double, 2>& b) {
  const double dx = b[0] - a[0];
  const double dy = b[1] - a[1];
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

// The states that follow `next` and their probabilities: `next` alone, or with
// displaced-object values (ModelsDisplacedObjects) each object resting centred on a point (held by
// no hand) becoming off-centre there with probability agent.displacement_probability, independently
// (an unintended change the models expect, so that seeing one is not an impossible observation).
std::vector<std::pair<DiscreteState, double>> WithDisplacements(const Scenario& s,
                                                                const DiscreteState& next) {
  std::vector<std::pair<DiscreteState, double>> out = {{next, 1.0}};
  const double q = s.agent.displacement_probability;
  if (!ModelsDisplacedObjects(s) || q <= 0.0) return out;
  for (std::size_t o = 0; o < next.objects.size(); ++o) {
    const int where = next.objects[o];
    if (where == kNoPoint || IsOffCentre(where)) continue;
    // a hand at the object's point holds it (Holds): a held object is not displaced
    if (std::find(next.hands.begin(), next.hands.end(), where) != next.hands.end()) continue;
    const std::size_t before = out.size();
    for (std::size_t k = 0; k < before; ++k) {
      DiscreteState displaced = out[k].first;
      displaced.objects[o] = OffCentre(where);
      out.emplace_back(std::move(displaced), out[k].second * q);
      out[k].second *= 1.0 - q;
    }
  }
  return out;
}

// The states a transition `t` from `before` may end in, and their probabilities: t.next alone,
// or, when t is a carry (kPlaced) by robot `robot` and the models have displaced-object values,
// with agent.drop_probability the carried object dropped on the way instead: at one of the points
// DropLandingPoints gives (agent.drop_landing, agent.drop_radius), centred or displaced, evenly
// (a point the component has no value for counts as the object outside, when it has that
// value). The hands are as in t.next (a hand that lost its object returns to rest). Another
// unintended change the models expect, so that seeing a dropped object is not an impossible
// observation.
std::vector<std::pair<DiscreteState, double>> WithDrops(const Scenario& s,
                                                        const ControllerModel& cm, int robot,
                                                        const DiscreteState& before,
                                                        const Transition& t) {
  std::vector<std::pair<DiscreteState, double>> out = {{t.next, 1.0}};
  const double drop = s.agent.drop_probability;
  if (t.outcome != Outcome::kPlaced || drop <= 0.0 || !ModelsDisplacedObjects(s)) return out;
  std::size_t carried = before.objects.size();
  for (std::size_t o = 0; o < before.objects.size(); ++o) {
    if (before.objects[o] != t.next.objects[o]) carried = o;
  }
  if (carried == before.objects.size()) return out;  // set down where it lay: nothing to drop
  const std::vector<int> points =
      s.agent.drop_landing == DropLanding::kAnywhere
          ? AllPoints(s.grid)
          : DropLandingPoints(s.grid, PointOf(before.objects[carried]),
                              PointOf(t.next.objects[carried]),
                              s.robots[static_cast<std::size_t>(robot)].home, s.agent.drop_radius);
  const double each = drop / (2.0 * static_cast<double>(points.size()));
  out[0].second = 1.0 - drop;
  for (const int p : points) {
    for (const int value : {p, OffCentre(p)}) {
      DiscreteState dropped = t.next;
      dropped.objects[carried] = value;
      if (JointIndex(cm, dropped) < 0) dropped.objects[carried] = kNoPoint;
      if (JointIndex(cm, dropped) < 0) continue;
      out.emplace_back(std::move(dropped), each);
    }
  }
  return out;
}

}  // namespace

std::vector<int> DropLandingPoints(const Grid& grid, int from, int to, int home, double radius) {
  const std::array<double, 2>& a = grid.points[static_cast<std::size_t>(from)].xy;
  const std::array<double, 2>& b = grid.points[static_cast<std::size_t>(to)].xy;
  std::vector<int> points;
  for (std::size_t p = 0; p < grid.points.size(); ++p) {
    const int index = static_cast<int>(p);
    if (index == from || index == to || index == home ||
        DistanceToSegment(grid.points[p].xy, a, b) <= radius) {
      points.push_back(index);
    }
  }
  return points;
}

core::SparseMatrix TransitionB(const Scenario& s, const ControllerModel& cm,
                               const std::vector<DiscreteState>& states,
                               const RobotAction& action) {
  const long n = static_cast<long>(states.size());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(n));
  for (long flat = 0; flat < n; ++flat) {
    const Transition t = ApplyRules(s, states[flat], action);
    // agent.b_noise: a move that would change the state may not happen at all
    const bool may_fail = s.agent.b_noise > 0.0 && !(t.next == states[flat]);
    const double p_happens = may_fail ? 1.0 - s.agent.b_noise : 1.0;
    if (may_fail) triplets.emplace_back(flat, flat, s.agent.b_noise);
    for (const auto& [after, p_after] : WithDrops(s, cm, action.robot, states[flat], t)) {
      for (const auto& [next_state, p] : WithDisplacements(s, after)) {
        const long next = JointIndex(cm, next_state);
        ECAIF_DEMAND(next >= 0);
        triplets.emplace_back(next, flat, p_happens * p_after * p);  // duplicates are summed
      }
    }
  }
  core::SparseMatrix B(n, n);
  B.setFromTriplets(triplets.begin(), triplets.end());
  return B;
}

}  // namespace ecaif::scenarios::internal
