#pragma once

// The three ways LayoutStatesInfoGain (core/component_layout.h) computes the predicted joint
// outcome's negative entropy sum_o q(o) log(q(o) + exp(-16)) of a sparse belief through a
// component layout, one file each, and the pieces they share. Internal to the core: only
// core/component_layout.cc and core/layout/*.cc include this.
//
// Every path reads the states of `joint` whose probability is above `threshold`
// (InfoGainThreshold(), pymdp's exp(-16)) and ignores the others; all three agree within
// rounding (about 1e-15 relative). LayoutStatesInfoGain chooses the cheapest by a cost model.

#include <cstddef>
#include <vector>

#include "core/component_layout.h"

namespace ecaif::core::layout_internal {

// Returns per-thread buffer `which` (0, 1 or 2) resized to `size` doubles, all zero. The
// outcome-class and the contraction paths take their tensors from here, so scoring many
// beliefs on one thread allocates only when a tensor grows.
Eigen::VectorXd& ZeroScratch(int which, Eigen::Index size);

// Returns the operations per input entry of contracting a tensor along axis m with a_m (the
// split into a row constant and a sparse remainder when that is cheaper, else a dense product),
// for the cost model.
double AxisCost(const ComponentLayout& layout, std::size_t m);

// The per-state path (core/layout/per_state.cc): every state's joint outcomes expanded as
// (C-order outcome index, probability) pairs, sorted and summed per outcome. Costs about
// support x prod_m max_nonzeros[m] log of that; the cheapest when each state has few outcomes.
double PerStateOutcomeNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                                      double threshold);

// The dense-contraction path (core/layout/contraction.cc): the belief as a dense tensor over
// the components, contracted with a_m along axis m, m = 0 .. M-1. Costs about the number of
// joint states times sum_m AxisCost plus prod_m num_obs[m]; the cheapest for a wide support.
double ContractedOutcomeNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                                        double threshold);

// The outcome classes of a sparse belief when every a_m has a uniform off-diagonal
// (HasUniformOffDiagonal): per modality m, the distinct values of component m among the
// support states (class 0 .. values[m].size() - 1, in order of first appearance) and one class
// more for every other outcome value, which all have the same predicted probability. There are
// prod_m (values[m].size() + 1) classes instead of prod_m num_obs[m] outcomes.
struct OutcomeClasses {
  std::vector<std::vector<int>> values;  // [m]: the support's distinct values of component m
  std::vector<std::vector<int>> slot;    // [m][value]: its class, or -1
};

// Returns true when a_m is square with one constant in every row and a diagonal remainder (an
// identity, or a noisy identity with the rest spread evenly over the other values): then every
// outcome value that no state of a support has in component m has one probability.
bool HasUniformOffDiagonal(const ComponentLayout& layout, std::size_t m);

// Fills `classes` (its contents on entry do not matter) from the states of `joint` above
// `threshold`; returns the number of classes, prod_m (values[m].size() + 1), as a double.
double CountOutcomeClasses(const ComponentLayout& layout, const JointSupport& joint,
                           double threshold, OutcomeClasses& classes);

// Per modality m and outcome class c of an OutcomeClasses: of[m][c], an earlier class of axis m
// whose value's slice of the belief (its states above the threshold with component m at that
// value, as a function of the other components) looks equal to c's by an order-independent
// hash, with the same count of states and the same diagonal entry of a_m; c itself when none
// does, and for the class of the other values. Swapping two values with equal slices leaves the
// belief and the predicted joint outcome unchanged, so their classes' probabilities are equal
// bit for bit (the contraction computes them by the same operations on the same numbers).
struct ClassRepresentatives {
  std::vector<std::vector<int>> of;  // [m][class]: its representative class, <= class
};

// Fills `representatives` (its contents on entry do not matter) for `classes` from
// CountOutcomeClasses of the same joint and threshold, every a_m HasUniformOffDiagonal: one
// hash per state and modality. A hash collision makes a wrong representative, which
// ClassOutcomeNegativeEntropy detects (the probabilities differ) at the cost of one logarithm.
void FindClassRepresentatives(const ComponentLayout& layout, const JointSupport& joint,
                              double threshold, const OutcomeClasses& classes,
                              ClassRepresentatives& representatives);

// The outcome-class path (core/layout/outcome_classes.cc), for `classes` from
// CountOutcomeClasses of the same joint and threshold, every a_m HasUniformOffDiagonal: the
// belief as a tensor over the support's values, contracted along each axis m with a_m
// restricted to those values plus one row for all the other outcome values, each class's term
// counted as many times as it has outcomes. Costs about 10 operations per class and a
// logarithm per class, except that with `representatives` (FindClassRepresentatives) a class
// whose representative class holds a bitwise equal probability takes its logarithm from there.
// The result is the same bit for bit with or without them, whatever earlier classes they name
// (of[m][c] in [0, c]); `logs` (when not null) gets the number of logarithms computed.
double ClassOutcomeNegativeEntropy(const ComponentLayout& layout, const JointSupport& joint,
                                   double threshold, const OutcomeClasses& classes,
                                   const ClassRepresentatives* representatives = nullptr,
                                   std::size_t* logs = nullptr);

}  // namespace ecaif::core::layout_internal
