// The tree planner's sparse walk (core/planners/tree_sparse.h).
#include "core/planners/tree_sparse.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

#include "common/seed.h"
#include "core/planner.h"

namespace ecaif::core::planners {

SparseWalk::SparseWalk(const GenerativeModel& model, const TreeOptions& options,
                       const ParameterWeights& weights,
                       const std::vector<std::vector<std::vector<int>>>& targets,
                       const std::vector<Eigen::VectorXd>& log_preferences, TreeMemo& memo)
    : model_(model),
      options_(options),
      weights_(weights),
      targets_(targets),
      log_preferences_(log_preferences),
      memo_(memo) {
  for (int n : model.num_states) scratch_.emplace_back(Eigen::VectorXd::Zero(n));
  levels_.resize(static_cast<std::size_t>(options.policy_len) + 1);
}

SparseBelief SparseWalk::Root(const Belief& qs) const {
  SparseBelief root;
  for (std::size_t f = 0; f < qs.size(); ++f) {
    std::vector<std::pair<int, double>> entries;
    for (Eigen::Index s = 0; s < qs[f].size(); ++s) {
      if (qs[f][s] != 0.0) entries.emplace_back(static_cast<int>(s), qs[f][s]);
    }
    root.factors.push_back(Compress(std::move(entries)));
  }
  return root;
}

std::vector<int> SparseWalk::Expand(int id, const SparseBelief& belief, int depth) {
  if (id >= 0 && memo_.ExpandedTo(id, depth)) return memo_.node(id).children;
  const std::size_t num_joint_actions = memo_.num_joint_actions();
  std::vector<int> children(num_joint_actions);
  std::vector<double> edges(options_.use_param && !weights_.wB.empty() ? num_joint_actions : 0);
  SparseBelief& child = levels_[static_cast<std::size_t>(depth)];
  for (std::size_t a = 0; a < num_joint_actions; ++a) {
    Predict(belief, memo_.joint_action(a), child);
    if (!edges.empty()) edges[a] = EdgeGain(belief, memo_.joint_action(a), child);
    children[a] = Intern(child);
    if (depth > 1) Expand(children[a], child, depth - 1);
  }
  memo_.Finish(id, children, edges, depth);
  return children;
}

std::vector<std::pair<int, double>> SparseWalk::Compress(
    std::vector<std::pair<int, double>> entries) const {
  entries = PruneToMass(std::move(entries), options_.prune_mass);
  double tail = 0.0;
  for (const auto& entry : entries) {
    if (entry.second < options_.belief_floor) tail += entry.second;
  }
  if (tail == 0.0 || tail >= options_.tail_budget) return entries;
  std::vector<std::pair<int, double>> kept;
  for (const auto& entry : entries) {
    if (entry.second >= options_.belief_floor) kept.push_back(entry);
  }
  return kept;
}

void SparseWalk::Predict(const SparseBelief& belief, const std::vector<int>& action,
                         SparseBelief& next) {
  next.factors.resize(belief.factors.size());
  for (std::size_t f = 0; f < belief.factors.size(); ++f) {
    const SparseMatrix& b = model_.B[f][static_cast<std::size_t>(action[f])];
    Eigen::VectorXd& dense = scratch_[f];
    touched_.clear();
    const std::vector<int>& target = targets_[f][static_cast<std::size_t>(action[f])];
    // a wide belief's prediction is read back by one ordered pass (the same entries as sorting
    // the touched states), so the touched states need not be listed
    const bool wide = belief.factors[f].size() * 8 > static_cast<std::size_t>(dense.size());
    if (!target.empty() && wide) {
      for (const auto& [s, q] : belief.factors[f]) dense[target[static_cast<std::size_t>(s)]] += q;
    } else if (!target.empty()) {
      for (const auto& [s, q] : belief.factors[f]) {
        const int row = target[static_cast<std::size_t>(s)];
        if (dense[row] == 0.0) touched_.push_back(row);
        dense[row] += q;
      }
    } else {
      for (const auto& [s, q] : belief.factors[f]) {
        for (SparseMatrix::InnerIterator it(b, s); it; ++it) {
          if (dense[it.row()] == 0.0) touched_.push_back(static_cast<int>(it.row()));
          dense[it.row()] += q * it.value();
        }
      }
    }
    std::vector<std::pair<int, double>>& entries = next.factors[f];
    entries.clear();
    if (wide || touched_.size() * 8 > static_cast<std::size_t>(dense.size())) {
      // a dense result: one ordered pass beats sorting the touched states
      for (Eigen::Index s = 0; s < dense.size(); ++s) {
        if (dense[s] != 0.0) entries.emplace_back(static_cast<int>(s), dense[s]);
        dense[s] = 0.0;
      }
    } else {
      std::sort(touched_.begin(), touched_.end());
      for (int s : touched_) {
        if (dense[s] != 0.0) entries.emplace_back(s, dense[s]);
        dense[s] = 0.0;
      }
    }
    if (options_.prune_mass > 0.0 || options_.belief_floor > 0.0)
      entries = Compress(std::move(entries));
  }
}

StepValue SparseWalk::Evaluate(const SparseBelief& belief) {
  JointSupport& joint = joint_;
  joint.assign(1, {0, 1.0});
  if (belief.factors.size() == 1) {
    // one factor: its entries (0 * n + s and 1.0 * p, exactly)
    joint.clear();
    joint.reserve(belief.factors[0].size());
    for (const auto& [s, p] : belief.factors[0]) joint.emplace_back(s, p);
  }
  for (std::size_t f = belief.factors.size() == 1 ? 1 : 0; f < belief.factors.size(); ++f) {
    joint_next_.clear();
    joint_next_.reserve(joint.size() * belief.factors[f].size());
    for (const auto& [index, q] : joint) {
      for (const auto& [s, p] : belief.factors[f]) {
        joint_next_.emplace_back(index * model_.num_states[f] + s, q * p);
      }
    }
    joint.swap(joint_next_);
  }
  StepValue value;
  if (options_.use_utility) {
    value.utility = ExpectedUtility(PredictObservations(model_, joint), log_preferences_);
  }
  if (options_.use_states_info_gain) value.info_gain = StatesInfoGain(model_, joint);
  if (options_.use_param && !weights_.wA.empty()) {
    value.param_info_gain = ParamInfoGainA(weights_, PredictObservations(model_, joint), joint);
  }
  return value;
}

double SparseWalk::EdgeGain(const SparseBelief& belief, const std::vector<int>& action,
                            const SparseBelief& next) {
  double gain = 0.0;
  for (std::size_t f = 0; f < belief.factors.size(); ++f) {
    Eigen::VectorXd& dense = scratch_[f];
    for (const auto& [s, q] : next.factors[f]) dense[s] = q;
    gain += ParamInfoGainB(weights_, static_cast<int>(f), action[f], belief.factors[f], dense);
    for (const auto& entry : next.factors[f]) dense[entry.first] = 0.0;
  }
  return gain;
}

namespace {

// Mixes `word` into one lane (x, y) of the belief hash: one multiply each.
inline void MixWord(std::uint64_t word, std::uint64_t& x, std::uint64_t& y) {
  x = (x ^ word) * 0x9e3779b97f4a7c15ULL;
  x ^= x >> 32;
  y = (y + word) * 0xff51afd7ed558ccdULL;
  y ^= y >> 29;
}

}  // namespace

Key SparseWalk::Hash(const SparseBelief& belief) const {
  // every entry's word first, then four independent lanes (word i to lane i % 4) whose
  // multiplies overlap, and a full mix of every lane at the end
  const bool exact = options_.exact;
  const double inverse = exact ? 0.0 : 1.0 / options_.memo_tolerance;
  std::size_t capacity = 0;
  for (const auto& factor : belief.factors) capacity += factor.size() + 1;
  words_.resize(capacity);
  std::uint64_t* words = words_.data();
  std::size_t count = 0;
  for (std::size_t f = 0; f < belief.factors.size(); ++f) {
    const std::uint64_t factor = (0xfffff000ULL + f) * 0xd6e8feb86659fd93ULL;
    const std::size_t first = count;
    for (const auto& [s, q] : belief.factors[f]) {
      std::uint64_t bits = 0;
      if (exact) {
        std::memcpy(&bits, &q, sizeof bits);
      } else {
        // q >= 0: rounding half up is llround
        // NOLINTNEXTLINE(bugprone-incorrect-roundings): half up by design; the keys must not move
        const auto grid = static_cast<std::uint64_t>(q * inverse + 0.5);
        if (grid == 0) continue;
        bits = grid;
      }
      words[count++] = bits ^ (static_cast<std::uint64_t>(s) * 0xc2b2ae3d27d4eb4fULL) ^ factor;
    }
    // the factor's length ends it, so that entries cannot move between factors unseen
    words[count] = factor ^ (count - first);
    ++count;
  }
  std::uint64_t a0 = 0x243f6a8885a308d3ULL, a1 = 0xa4093822299f31d0ULL;
  std::uint64_t a2 = 0x082efa98ec4e6c89ULL, a3 = 0x452821e638d01377ULL;
  std::uint64_t b0 = 0x13198a2e03707344ULL, b1 = 0xbe5466cf34e90c6cULL;
  std::uint64_t b2 = 0xc0ac29b7c97c50ddULL, b3 = 0x3f84d5b5b5470917ULL;
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    MixWord(words[i], a0, b0);
    MixWord(words[i + 1], a1, b1);
    MixWord(words[i + 2], a2, b2);
    MixWord(words[i + 3], a3, b3);
  }
  for (; i < count; ++i) MixWord(words[i], a0, b0);
  std::uint64_t key_a = common::Splitmix64(a0 ^ count);
  std::uint64_t key_b = common::Splitmix64(b0 ^ count);
  for (const std::uint64_t lane : {a1, a2, a3}) key_a = common::Splitmix64(key_a ^ lane);
  for (const std::uint64_t lane : {b1, b2, b3}) key_b = common::Splitmix64(key_b ^ lane);
  return Key{key_a, common::Splitmix64(key_b ^ key_a)};
}

int SparseWalk::Intern(const SparseBelief& belief) {
  const Key key = Hash(belief);
  const int found = memo_.Lookup(key);
  return found >= 0 ? found : memo_.AddNode(key, Evaluate(belief));
}

}  // namespace ecaif::core::planners
