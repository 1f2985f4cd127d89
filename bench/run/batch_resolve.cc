// The batch's request checked and resolved into its conditions and canonical episode list
// (ResolveBatch, CanonicalPosition of bench/run/batch.h); split from batch.cc, which runs it.
#include "bench/run/batch.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bench/output/video.h"  // (the encoder check only: the files reporter writes videos)
#include "bench/run/reach_check.h"
#include "bench/run/sweep.h"
#include "worlds/make_world.h"

namespace ecaif::bench {
namespace {

// the error of a sweep combination whose overrides did not apply (`message`, the scenario's
// error): it names the sweep value's place in the sweep file when the message quotes one of the
// combination's overrides, else the sweep file
BatchInputError SweepValueError(const BatchRequest& request, const SweepCombination& combination,
                                const std::string& message) {
  std::string where = request.sweep_path;
  for (std::size_t i = 0; i < combination.overrides.size(); ++i) {
    if (message.find("\"" + combination.overrides[i] + "\"") != std::string::npos) {
      where = combination.locations[i];
    }
  }
  return BatchInputError("--sweep: " + where + ": " + message);
}

// the conditions of `request`: one "default" without a sweep, else one per combination
std::vector<Condition> ResolveConditions(const BatchRequest& request,
                                         const scenarios::Scenario& base) {
  if (request.sweep_path.empty()) return {Condition{"default", {}, base}};
  std::vector<SweepCombination> combinations;
  try {
    combinations = LoadSweep(request.sweep_path);
  } catch (const SweepError& e) {
    throw BatchInputError(std::string("--sweep: ") + e.what());
  }
  std::vector<Condition> conditions;
  for (const SweepCombination& combination : combinations) {
    Condition c;
    c.overrides = combination.overrides;
    for (const std::string& o : c.overrides) c.name += (c.name.empty() ? "" : " ") + o;
    std::vector<std::string> overrides = request.overrides;
    overrides.insert(overrides.end(), c.overrides.begin(), c.overrides.end());
    try {
      c.scenario = scenarios::LoadScenario(request.scenario_path, overrides);
    } catch (const scenarios::ScenarioError& e) {
      throw SweepValueError(request, combination, e.what());
    }
    conditions.push_back(std::move(c));
  }
  return conditions;
}

}  // namespace

std::size_t CanonicalPosition(const BatchShape& shape, std::size_t condition,
                              std::size_t case_index, std::size_t agent, std::uint64_t seed_offset,
                              std::size_t trial_offset) {
  return (((condition * shape.cases + case_index) * shape.agents + agent) * shape.seeds +
          static_cast<std::size_t>(seed_offset)) *
             shape.trials +
         trial_offset;
}

namespace {

// the cases of `request`: its order, else the scenario's; throws BatchInputError for a case
// named twice or not in the scenario
std::vector<scenarios::Case> ResolveCases(const BatchRequest& request,
                                          const scenarios::Scenario& s) {
  std::vector<scenarios::Case> cases;
  if (request.cases.empty()) cases = s.cases;
  for (const std::string& name : request.cases) {
    for (const scenarios::Case& c : cases) {
      if (c.name == name) throw BatchInputError("--case: " + name + " is given twice");
    }
    try {
      cases.push_back(scenarios::FindCase(s, name));
    } catch (const scenarios::ScenarioError& e) {
      throw BatchInputError(std::string("--case: ") + e.what());
    }
  }
  return cases;
}

// the agents: a sweep's when the command line named none (stored into `resolved`, the request
// the batch records), the built-ins in registry order (EC-AIF first), then the process agents;
// throws BatchInputError for a sweep or an agent that does not read
std::vector<agents::AgentSpec> ResolveAgents(const BatchRequest& request, BatchRequest& resolved) {
  if (request.agents_from_sweep && !request.sweep_path.empty()) {
    try {
      const std::vector<agents::AgentSpec> from_sweep = LoadSweepAgents(request.sweep_path);
      if (!from_sweep.empty()) resolved.agents = from_sweep;
    } catch (const SweepError& e) {
      throw BatchInputError(std::string("--sweep: ") + e.what());
    }
  }
  resolved.agents_from_sweep = false;
  try {
    return agents::CanonicalAgentOrder(resolved.agents);
  } catch (const std::invalid_argument& e) {
    throw BatchInputError(std::string("--agent: ") + e.what());
  }
}

// throws BatchInputError "OPTION: expected an integer >= 1, found VALUE" when `value` < 1
void CheckAtLeastOne(const char* option, int value) {
  if (value < 1) {
    throw BatchInputError(std::string(option) + ": expected an integer >= 1, found " +
                          std::to_string(value));
  }
}

// checks the request's numbers and backend: throws BatchInputError naming the option
void CheckSettings(const BatchRequest& request) {
  if (!std::isfinite(request.agent_timeout_s) || request.agent_timeout_s <= 0) {
    throw BatchInputError("--agent-timeout: expected seconds > 0, found " +
                          std::to_string(request.agent_timeout_s));
  }
  if (!worlds::IsBackend(request.backend)) {
    throw BatchInputError("--backend: expected " + worlds::NameList(worlds::BackendNames()) +
                          ", found '" + request.backend + "'");
  }
  CheckAtLeastOne("--seeds", request.seeds);
  CheckAtLeastOne("--trials", request.trials);
  CheckAtLeastOne("--threads", request.threads);
}

// checks what rendering asks for (frames and videos need a rendering backend, no world factory
// of a test, --out and, for videos, an H.264 encoder) and the shard and the episode time limit:
// throws BatchInputError naming the option
void CheckRenderingAndLimits(const BatchRequest& request) {
  const std::string rendering = "--backend " + worlds::NameList(worlds::RenderingBackends());
  const bool renders = worlds::BackendRenders(request.backend) && !request.make_world;
  if (request.frames && !renders) {
    throw BatchInputError("--frames: rendered frames need " + rendering);
  }
  if (request.frames && request.out_dir.empty()) {
    throw BatchInputError("--frames: rendered frames need --out DIR");
  }
  if (request.video && !renders) {
    throw BatchInputError("--video: rendered videos need " + rendering);
  }
  if (request.video && request.out_dir.empty()) {
    throw BatchInputError("--video: rendered videos need --out DIR");
  }
  if (request.video && H264EncoderDescription().empty()) {
    throw BatchInputError(
        "--video: this FFmpeg has no H.264 encoder (Debian's libavcodec59 "
        "brings libx264)");
  }
  CheckAtLeastOne("--video-seeds", request.video_seeds);
  if (request.shard.index < 1 || request.shard.index > request.shard.count) {
    throw BatchInputError("--shard: expected K/N with 1 <= K <= N, found '" +
                          ShardText(request.shard) + "'");
  }
  if (!std::isfinite(request.episode_time_limit_s) || request.episode_time_limit_s < 0) {
    throw BatchInputError("--episode-timeout: expected seconds >= 0 (0: no limit), found " +
                          std::to_string(request.episode_time_limit_s));
  }
}

// lists the episodes of `info` in canonical order (conditions, cases, agents, seeds, trials),
// keeping this shard's share: whole sequences of trials, every shard.count-th one
void ListEpisodes(const BatchRequest& request, BatchInfo& info) {
  const auto count = static_cast<std::size_t>(request.shard.count);
  const auto index = static_cast<std::size_t>(request.shard.index - 1);
  const BatchShape shape{info.cases.size(), info.agents.size(),
                         static_cast<std::size_t>(request.seeds),
                         static_cast<std::size_t>(request.trials)};
  for (std::size_t k = 0; k < info.conditions.size(); ++k) {
    for (std::size_t c = 0; c < info.cases.size(); ++c) {
      for (std::size_t a = 0; a < info.agents.size(); ++a) {
        for (std::uint64_t n = 0; n < shape.seeds; ++n) {
          const std::size_t sequence = CanonicalPosition(shape, k, c, a, n) / shape.trials;
          if (sequence % count != index) continue;
          for (std::size_t t = 0; t < shape.trials; ++t) {
            info.episodes.push_back({CanonicalPosition(shape, k, c, a, n, t), static_cast<int>(k),
                                     static_cast<int>(c), static_cast<int>(a), info.agents[a].name,
                                     info.first_seed + n, static_cast<int>(t) + 1});
          }
        }
      }
    }
  }
  info.total_episodes =
      info.conditions.size() * shape.cases * shape.agents * shape.seeds * shape.trials;
}

}  // namespace

BatchInfo ResolveBatch(const BatchRequest& request) {
  BatchInfo info;
  info.request = request;
  info.request.make_world = nullptr;
  try {
    info.scenario = scenarios::LoadScenario(request.scenario_path, request.overrides);
  } catch (const scenarios::ScenarioError& e) {
    throw BatchInputError(e.what());
  }
  const scenarios::Scenario& s = info.scenario;
  info.cases = ResolveCases(request, s);
  info.agents = ResolveAgents(request, info.request);
  CheckSettings(request);
  CheckRenderingAndLimits(request);
  info.conditions = ResolveConditions(request, s);
  // reach: auto from physics, then the declared reach against physics (once per cell)
  ResolveAutoReach(&info.scenario);
  for (Condition& condition : info.conditions) ResolveAutoReach(&condition.scenario);
  if (worlds::BackendIsPhysical(request.backend) && request.check_reach && !request.make_world) {
    for (const Condition& condition : info.conditions) CheckReach(condition.scenario);
  }

  // the episodes in canonical order, then this shard's share
  info.first_seed = request.first_seed.value_or(s.seed);
  ListEpisodes(request, info);
  if (request.resume_done > info.episodes.size()) {
    throw BatchInputError("--resume: " + std::to_string(request.resume_done) +
                          " episodes are done, but the batch has only " +
                          std::to_string(info.episodes.size()));
  }
  // (a worker plays a whole sequence of trials)
  const auto trials = static_cast<std::size_t>(request.trials);
  const std::size_t sequences_left = info.episodes.size() / trials - request.resume_done / trials;
  info.threads = static_cast<int>(std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(request.threads), sequences_left)));
  return info;
}

}  // namespace ecaif::bench
