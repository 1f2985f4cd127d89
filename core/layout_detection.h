#pragma once

// Finding a model's component layout (core/component_layout.h) from its A matrices alone, for
// models that do not state it: a pymdp script's one joint factor, or a model file without
// "components".
//
// The layout sought reads the flat joint state s (all factors, C order) as a mixed-radix number
// with one digit per modality, modality 0 the most significant: s = sum_m k_m * stride_m, and
// modality m must read digit k_m only (every column of A[m] equals the column of its digit's
// value). Digits are found from the last modality (stride 1) to the first: a modality's column
// must not change with the lower digits, and its digit's size is the smallest period, among the
// divisors of what is left of the joint index, of its columns along the rest; the first modality
// takes whatever remains. The periods of a sequence that divide its length are the multiples of
// its smallest one, so whenever some layout of this shape exists this finds one (the smallest
// digits that fit; sizes may differ from the builder's where a modality sees two values alike,
// and a layout with other sizes is just as exact). A modality that reads nothing gets size 1.

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "core/component_layout.h"
#include "core/generative_model.h"

namespace ecaif::core {

// Largest sum over modalities of num_obs[m] * sizes[m] that DetectComponentLayout accepts: the
// layout stores each modality's matrix dense (8 bytes an entry), so a larger one would cost more
// memory than the fast path saves (32 MB at this bound).
inline constexpr std::size_t kMaxDetectedLayoutEntries = std::size_t{1} << 22;

// Returns the component sizes (one per modality, the first slowest, product equal to the number
// of flat joint states) for which modality m reads component m only, as described at the top of
// this file, or nullopt when A has no such structure. Columns are compared exactly (explicit
// zeros ignored, as MakeComponentLayout does). Cost: O(joint states x (nonzeros per column +
// log joint states)) per modality. Precondition: the model's A has one matrix per modality, each
// num_obs[m] x prod(num_states) (ValidateModel).
std::optional<std::vector<int>> DetectComponentSizes(const GenerativeModel& model);

// Returns MakeComponentLayout(model, sizes) for the sizes DetectComponentSizes finds, or null
// when it finds none or when sum_m num_obs[m] * sizes[m] exceeds `max_entries`. A model with one
// modality always has the one-component layout {joint states}. Same precondition.
std::shared_ptr<const ComponentLayout> DetectComponentLayout(
    const GenerativeModel& model, std::size_t max_entries = kMaxDetectedLayoutEntries);

}  // namespace ecaif::core
