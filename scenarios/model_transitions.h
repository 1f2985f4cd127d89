#pragma once

// Internal to the model builders (not part of the public API): the B of one control, built by
// model_transitions.cc for model_builder.cc.

#include <vector>

#include "core/generative_model.h"
#include "scenarios/model_builder.h"
#include "scenarios/rules.h"
#include "scenarios/scenario.h"

namespace ecaif::scenarios::internal {

// Returns the grid points (indices, in grid order) where the models expect a carry from point
// `from` to point `to` to drop its object with agent.drop_landing near_path: `from`, `to`, the
// carrying robot's `home` (a hand whose move fails returns to rest, above its home, with what
// it still holds), and every point within x-y distance `radius` (metres) of the straight
// segment between `from` and `to`. Every argument but `radius` is an index of grid.points;
// `from` equal to `to` makes the segment a point.
std::vector<int> DropLandingPoints(const Grid& grid, int from, int to, int home, double radius);

// Returns the B of control `action` over the joint states `states` (states[i] is what joint
// index i stands for; states.size() x states.size(), column = from, row = to): rules 1-5 of
// docs/semantics.md from each state (paper eq. 3); with agent.b_noise = b > 0 a move that would
// change the state keeps it instead with probability b; with displaced-object values
// (ModelsDisplacedObjects) a carry may drop its object on the way (agent.drop_probability, at the
// points agent.drop_landing gives) and each object resting centred may become off-centre
// (agent.displacement_probability). `cm` gives the components the joint index is made of
// (JointIndex); its model is not read. Aborts (ECAIF_DEMAND) when a next state is not
// representable in `cm`.
core::SparseMatrix TransitionB(const Scenario& s, const ControllerModel& cm,
                               const std::vector<DiscreteState>& states, const RobotAction& action);

}  // namespace ecaif::scenarios::internal
