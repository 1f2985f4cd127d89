// Benchmark of whole Algorithm-1 episodes on the MuJoCo world (scenarios/mujoco_world.h): the
// wall and simulated time per episode and per sent action, for every case of the paper x both
// agents, with the current settings and, when `--legacy_scene=PATH` names the scene as it was
// before the speed-up (dt 2 ms), with the settings of that time
// (LegacyOptions below), in one run of one binary. Run from the repository root, e.g.
//   mkdir -p /tmp/legacy && for f in scene ur5e cobotta; do
//     git show ada921e:models/$f.xml > /tmp/legacy/$f.xml; done
//   build/bin/ecaif_mujoco_benchmark --legacy_scene=/tmp/legacy/scene.xml --seeds=5
// Counters per row (case/agent/settings): episode_wall_s and action_wall_s (mean wall time of
// an episode and of a sent action), action_sim_s (mean simulated time of a sent action),
// actions (sent actions per episode), success_rate and worst_place_error_mm (largest x-y
// distance of the object from the target at the end of a successful episode).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "scenarios/episode_runner.h"
#include "scenarios/model_builder.h"
#include "scenarios/mujoco_world.h"
#include "scenarios/scenario.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";

std::string& LegacyScene() {
  static std::string path;
  return path;
}

int& Seeds() {
  static int seeds = 3;
  return seeds;
}

// The settings of the MuJoCo world before the speed-up (commit ada921e): free moves at
// 1.0 rad/s (COBOTTA 0.8), carries at 0.4, descents and lifts at 0.25, 2 rad/s^2, 0.6 s per
// gripper motion, 1.5 s settle timeout, every move planned with RRTConnect, grasp poses of
// either yaw, no friction jitter.
MujocoWorldOptions LegacyOptions() {
  MujocoWorldOptions options;
  options.skills.acceleration = 2.0;
  options.skills.grip_time = 0.6;
  options.skills.settle_timeout = 1.5;
  options.skills.planner_options.try_straight_line = false;
  options.skills.keep_grasp_yaw = false;
  options.friction_jitter = 0.0;
  for (auto& [prefix, config] : options.robot_configs) {
    config.free_speed = prefix == "cobotta" ? 0.8 : 1.0;
    config.carry_speed = 0.4;
    config.approach_speed = 0.25;
    config.lift_speed = 0.25;
  }
  return options;
}

void BM_MujocoEpisodes(benchmark::State& state, const char* case_name, AgentKind kind,
                       bool legacy) {
  if (legacy && LegacyScene().empty()) {
    state.SkipWithError("no --legacy_scene given");
    return;
  }
  std::vector<std::string> overrides;
  if (legacy) overrides.push_back("scene=" + LegacyScene());
  const Scenario scenario = LoadScenario(kPaper, overrides);
  const Case& c = FindCase(scenario, case_name);
  const CaseModels models = BuildCaseModels(scenario, c, kind);
  MujocoWorld world(scenario, legacy ? LegacyOptions() : MujocoWorldOptions{});
  double wall = 0.0, sim = 0.0, worst_error = 0.0;
  int actions = 0, successes = 0, episodes = 0;
  for (auto _ : state) {
    for (int seed = 0; seed < Seeds(); ++seed) {
      const EpisodeResult r = RunEpisode(scenario, c, models, seed, world);
      wall += r.episode.wall_time_s;
      sim += r.episode.sim_time_s;
      for (const DecisionRecord& d : r.decisions) actions += d.sent;
      successes += r.episode.success;
      ++episodes;
      if (r.episode.success) {
        // distance of the object from its final target, x-y
        const Eigen::Vector3d p_WO = world.simulation().Observe().p_WO;
        const GridPoint& target = scenario.grid.points[r.episode.final_target];
        worst_error =
            std::max(worst_error, std::hypot(p_WO.x() - target.xy[0], p_WO.y() - target.xy[1]));
      }
    }
  }
  state.counters["episode_wall_s"] = wall / episodes;
  state.counters["episode_sim_s"] = sim / episodes;
  state.counters["action_wall_s"] = actions > 0 ? wall / actions : 0.0;
  state.counters["action_sim_s"] = actions > 0 ? sim / actions : 0.0;
  state.counters["actions"] = static_cast<double>(actions) / episodes;
  state.counters["success_rate"] = static_cast<double>(successes) / episodes;
  state.counters["worst_place_error_mm"] = 1e3 * worst_error;
}

// one row per case x agent x settings, each running Seeds() episodes once
void RegisterEpisodeBenchmarks() {
  static const char* const kCases[] = {"S1a", "S1b", "S1c", "S2a", "S2b", "S2c"};
  for (AgentKind kind : {AgentKind::kEcaif, AgentKind::kBaseline}) {
    for (const char* case_name : kCases) {
      for (bool legacy : {true, false}) {
        const std::string name = std::string("BM_MujocoEpisodes/") + case_name + "/" +
                                 AgentKindName(kind) + (legacy ? "/legacy" : "/current");
        benchmark::RegisterBenchmark(name.c_str(), BM_MujocoEpisodes, case_name, kind, legacy)
            ->Iterations(1)
            ->Unit(benchmark::kSecond);
      }
    }
  }
}

}  // namespace
}  // namespace ecaif::scenarios

// Google Benchmark's main, after taking this benchmark's own flags --legacy_scene=PATH and
// --seeds=N (episodes per row, default 3).
int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--legacy_scene=", 15) == 0) {
      ecaif::scenarios::LegacyScene() = argv[i] + 15;
    } else if (std::strncmp(argv[i], "--seeds=", 8) == 0) {
      ecaif::scenarios::Seeds() = std::atoi(argv[i] + 8);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  ecaif::scenarios::RegisterEpisodeBenchmarks();
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
