// Physics benchmark of the paper's cell (assembled from scenarios/data/paper.yaml): steps per
// second inside the harness (Simulation::Step, gravity compensation included) against the
// `mujoco-testspeed` sample on the same assembled file, in one run, and the planning time per
// skill move. Run from the repository root:
//   build/bin/ecaif_physics_benchmark
// The counter `harness_vs_testspeed` is the ratio of the two step rates (target >= 0.9).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "sim/cell.h"
#include "sim/simulation.h"
#include "sim/skills.h"
#include "worlds/mujoco_world.h"

namespace ecaif::sim {
namespace {

const std::string kPaper = std::string(ECAIF_SOURCE_DIR) + "/scenarios/data/paper.yaml";
constexpr int kSteps = 20000;

// The paper's cell, assembled once and written to a temporary file for mujoco-testspeed.
const std::string& CellFile() {
  static const std::string path = [] {
    std::string file =
        (std::filesystem::temp_directory_path() / "ecaif_physics_benchmark_cell.xml").string();
    std::ofstream(file) << AssembleCellXml(worlds::CellSpecOf(scenarios::LoadScenario(kPaper)));
    return file;
  }();
  return path;
}

// Steps per second that mujoco-testspeed reports for the scene (single thread), 0 on failure.
double TestspeedStepsPerSecond() {
  const std::string command =
      "mujoco-testspeed " + CellFile() + " " + std::to_string(kSteps) + " 1 0 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return 0.0;
  char line[512];
  double rate = 0.0;
  while (std::fgets(line, sizeof(line), pipe) != nullptr) {
    std::sscanf(line, " Steps per second : %lf", &rate);
  }
  pclose(pipe);
  return rate;
}

// The same number of steps from the same initial state (qpos0) as testspeed, in the harness.
void BM_HarnessStepsVsTestspeed(benchmark::State& state) {
  double harness_rate = 0.0;
  for (auto _ : state) {
    worlds::BoundCell cell = worlds::BuildCell(scenarios::LoadScenario(kPaper));
    Simulation& simulation = *cell.simulation;
    const auto start = std::chrono::steady_clock::now();
    simulation.Step(kSteps);
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    harness_rate = kSteps / elapsed.count();
  }
  const double testspeed_rate = TestspeedStepsPerSecond();
  state.counters["harness_steps_per_s"] = harness_rate;
  state.counters["testspeed_steps_per_s"] = testspeed_rate;
  state.counters["harness_vs_testspeed"] = testspeed_rate > 0 ? harness_rate / testspeed_rate : 0;
}
BENCHMARK(BM_HarnessStepsVsTestspeed)->Unit(benchmark::kMillisecond)->Iterations(3);

// Median wall time of the motion plans of a pick at P7-like target and a place (UR5e).
void BM_PlanningTimePerMove(benchmark::State& state) {
  std::vector<double> times;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const scenarios::Scenario paper = scenarios::LoadScenario(kPaper);
    worlds::BoundCell cell = worlds::BuildCell(paper);
    worlds::ResetToCase(paper, paper.cases.front(), &cell);
    Simulation& simulation = *cell.simulation;
    SkillRunner skills(simulation, {cell.robots.front()});
    const int arm = 0;
    const mjModel& model = simulation.model();
    // targets: the P7 and P12 markers of the cell
    const int p7 = mj_name2id(&model, mjOBJ_SITE, "grid_P7");
    const int p12 = mj_name2id(&model, mjOBJ_SITE, "grid_P12");
    for (int site : {p7, p12}) {
      const SkillResult result =
          skills.Move(arm, {model.site_pos[3 * site], model.site_pos[3 * site + 1]}, seed++);
      times.insert(times.end(), result.planning_times.begin(), result.planning_times.end());
    }
  }
  std::sort(times.begin(), times.end());
  state.counters["median_plan_ms"] = times.empty() ? 0 : 1e3 * times[times.size() / 2];
  state.counters["plans"] = static_cast<double>(times.size());
}
BENCHMARK(BM_PlanningTimePerMove)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
}  // namespace ecaif::sim

BENCHMARK_MAIN();
