#pragma once

// The fast sophisticated search's per-entry kernels (core/planners/sophisticated.cc): belief
// keys, the one-step posterior of a run of states, deterministic transitions. Internal to the
// core.

#include <cstdint>
#include <vector>

#include "core/component_layout.h"
#include "core/generative_model.h"

namespace ecaif::core::planners {

// Adds to sum_a and sum_b the key terms of the n entries of q (see FastSearch::Hash): each
// entry's bits, or with grid_inverse > 0 its value rounded to the grid (q * grid_inverse to the
// nearest integer, through the 2^52 offset; entries that round to 0 add nothing), mixed with the
// per-state salts and odd multipliers (n entries each). Branch-free, so that it vectorises;
// integer sums, so the result is the same for every vector width.
void KeyLanes(const double* __restrict q, Eigen::Index n, double grid_inverse,
              const std::uint64_t* __restrict salt_a, const std::uint64_t* __restrict salt_b,
              const std::uint64_t* __restrict multiplier_a,
              const std::uint64_t* __restrict multiplier_b, std::uint64_t& sum_a,
              std::uint64_t& sum_b);

// Writes out[i] = (prefix * row[i] + 1e-16) * (q[i] + 1e-16) for the n entries of a run (the
// unnormalised one-step posterior, the likelihood's earlier modalities in `prefix`) and returns
// their sum, in four running sums of a fixed pattern. `out` must not overlap q or row.
double PosteriorRun(const double* __restrict q, const double* __restrict row, double prefix,
                    Eigen::Index n, double* __restrict out);

// Returns target[s], the state column s of `b` sends all its mass to, when every column of `b`
// has one nonzero entry and it is 1; empty otherwise.
std::vector<int> DeterministicTarget(const SparseMatrix& b);

// Returns the nonzero states of `q` in increasing order when they are at most a quarter of its
// states; empty (the belief is dense) otherwise.
std::vector<int> SparseSupport(const Eigen::VectorXd& q);

// Adds to full[m] and kept[m] (one vector of layout.sizes[m] entries per modality) the
// components' marginals of the flat joint belief `joint` over every state and over the states
// above exp(-16) (InfoGainThreshold), by runs along the last component: its marginals entry by
// entry, the others once per run. `digits` is scratch space.
void AddMarginals(const ComponentLayout& layout, const Eigen::VectorXd& joint,
                  std::vector<Eigen::VectorXd>& full, std::vector<Eigen::VectorXd>& kept,
                  std::vector<int>& digits);

// AddMarginals over the nonzero states `support` of `joint` (in increasing order) alone: the same
// sums in the same order, bit for bit, since every other state would add 0.
void AddSparseMarginals(const ComponentLayout& layout, const Eigen::VectorXd& joint,
                        const std::vector<int>& support, std::vector<Eigen::VectorXd>& full,
                        std::vector<Eigen::VectorXd>& kept);

}  // namespace ecaif::core::planners
