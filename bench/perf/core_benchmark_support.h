#pragma once

// What the core's benchmarks (bench/perf/core_benchmark.cc, core_agreement_benchmark.cc,
// core_learning_benchmark.cc) share: the paper's scenario with given agent settings, a case's
// first model and observation, and the process's peak memory.

#include <string>
#include <utility>
#include <vector>

#include "core/inference.h"
#include "scenarios/model_builder.h"
#include "scenarios/scenario.h"

namespace ecaif::bench::perf {

namespace core = ecaif::core;
namespace sc = ecaif::scenarios;

// The agent.a_noise values the benchmarks' `noise` argument indexes.
inline constexpr double kNoise[] = {0.0, 0.01, 0.05, 0.2};

// Returns the peak resident memory of this process so far, in MB (getrusage's ru_maxrss / 1024).
double PeakResidentMegabytes();

// Returns the path of scenarios/data/paper.yaml in the source tree.
std::string PaperPath();

// Returns a number as a YAML/override value with all its digits.
std::string Text(double x);

// Returns the paper's scenario with the given agent settings.
sc::Scenario Paper(double a_noise, int policy_len, std::vector<std::string> extra = {});

// Returns controller 0's EC-AIF model of case `c` of `scenario` and its first observation (the
// symbolic world reset with the scenario's seed).
std::pair<sc::ControllerModel, core::Observation> FirstStep(const sc::Scenario& scenario,
                                                            const sc::Case& c);

// Returns the paper's cell and cases with a second object at P12 (15^4 joint states) and the
// given overrides; false when paper.yaml has no object at P7 to put it after.
bool TwoObjects(const std::vector<std::string>& overrides, sc::Scenario* scenario);

}  // namespace ecaif::bench::perf
