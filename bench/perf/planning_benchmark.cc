// Planning and IK time per move in the EC-AIF cell (models/scene.xml), for both arms: each arm
// moves from its rest configuration to a pre-grasp pose 5 cm above each grid point it reaches,
// then from point to point. Reports the median planning time per move (counter median_ms) and
// the IK time and success rate per pose. Grid points are read from the scene's sites P1..P15.
// Set ECAIF_BENCH_VERBOSE=1 to print each move (status, search time, waypoints) on stderr.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "sim/arm.h"
#include "sim/ik.h"
#include "sim/motion_planner.h"

namespace ecaif::sim {
namespace {

struct Cell {
  std::unique_ptr<mjModel, void (*)(mjModel*)> model{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, void (*)(mjData*)> data{nullptr, mj_deleteData};
  double grasp_height = 0.024;
};

// the scene at its "home" keyframe, loaded once
Cell& TheCell() {
  static Cell cell = [] {
    Cell c;
    mju_user_warning = [](const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); };
    const std::string path = std::string(ECAIF_SOURCE_DIR) + "/models/scene.xml";
    char error[1000] = "";
    c.model.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
    if (!c.model) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), error);
      std::abort();
    }
    c.data.reset(mj_makeData(c.model.get()));
    const int home = mj_name2id(c.model.get(), mjOBJ_KEY, "home");
    if (home >= 0) mj_resetDataKeyframe(c.model.get(), c.data.get(), home);
    mj_forward(c.model.get(), c.data.get());
    const int grasp = mj_name2id(c.model.get(), mjOBJ_NUMERIC, "ecaif_grasp_height");
    if (grasp >= 0) c.grasp_height = c.model->numeric_data[c.model->numeric_adr[grasp]];
    return c;
  }();
  return cell;
}

ArmSpec Arm(const mjModel& model, const std::string& robot) {
  if (robot == "ur5e") {
    return MakeArmSpec(model,
                       {"ur5e_shoulder_pan", "ur5e_shoulder_lift", "ur5e_elbow", "ur5e_wrist_1",
                        "ur5e_wrist_2", "ur5e_wrist_3"},
                       "ur5e_tcp");
  }
  std::vector<std::string> joints;
  for (int i = 1; i <= 6; ++i) joints.push_back("cobotta_j" + std::to_string(i));
  return MakeArmSpec(model, joints, "cobotta_tcp");
}

// pre-grasp configurations (5 cm above the grasp height) at every grid point the arm reaches
std::vector<Eigen::VectorXd> PreGrasps(const Cell& cell, const ArmSpec& arm, int* tried) {
  std::unique_ptr<mjData, void (*)(mjData*)> scratch(
      mj_copyData(nullptr, cell.model.get(), cell.data.get()), mj_deleteData);
  const Eigen::VectorXd rest = GetArmConfiguration(arm, *cell.data);
  std::vector<Eigen::VectorXd> goals;
  std::mt19937_64 rng(3);
  *tried = 0;
  for (int i = 1; i <= 15; ++i) {
    const int site = mj_name2id(cell.model.get(), mjOBJ_SITE, ("P" + std::to_string(i)).c_str());
    if (site < 0) continue;
    ++*tried;
    const double* p = cell.data->site_xpos + 3 * site;
    const IkResult r =
        SolveTopDownIk(*cell.model, *scratch, arm,
                       {{p[0], p[1], p[2] + cell.grasp_height + 0.05}, 0.0}, rest, rng);
    if (r.status == IkStatus::kOk) goals.push_back(r.q);
  }
  return goals;
}

void BM_TopDownIk(benchmark::State& state, const std::string& robot) {
  Cell& cell = TheCell();
  const ArmSpec arm = Arm(*cell.model, robot);
  std::unique_ptr<mjData, void (*)(mjData*)> scratch(
      mj_copyData(nullptr, cell.model.get(), cell.data.get()), mj_deleteData);
  const Eigen::VectorXd rest = GetArmConfiguration(arm, *cell.data);
  std::mt19937_64 rng(9);
  int point = 0, solved = 0, solves = 0;
  for (auto _ : state) {
    const int site =
        mj_name2id(cell.model.get(), mjOBJ_SITE, ("P" + std::to_string(point + 1)).c_str());
    const double* p = cell.data->site_xpos + 3 * site;
    const IkResult r = SolveTopDownIk(*cell.model, *scratch, arm,
                                      {{p[0], p[1], p[2] + cell.grasp_height}, 0.0}, rest, rng);
    solved += r.status == IkStatus::kOk;
    ++solves;
    point = (point + 1) % 15;
  }
  state.counters["success_rate"] = static_cast<double>(solved) / std::max(1, solves);
}

void BM_PlanMove(benchmark::State& state, const std::string& robot) {
  Cell& cell = TheCell();
  const ArmSpec arm = Arm(*cell.model, robot);
  int tried = 0;
  const std::vector<Eigen::VectorXd> goals = PreGrasps(cell, arm, &tried);
  auto planner = MakeMotionPlanner("rrt_connect", *cell.model, arm);
  // moves: rest -> each pre-grasp, then pre-grasp i -> pre-grasp i + 1
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> moves;
  const Eigen::VectorXd rest = GetArmConfiguration(arm, *cell.data);
  for (std::size_t i = 0; i < goals.size(); ++i) {
    moves.emplace_back(rest, goals[i]);
    if (i + 1 < goals.size()) moves.emplace_back(goals[i], goals[i + 1]);
  }
  std::vector<double> times, search, simplify;
  int solved = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    MotionPlanRequest request;
    request.q_start = moves[k].first;
    request.q_goal = moves[k].second;
    request.qpos_world = Eigen::Map<const Eigen::VectorXd>(cell.data->qpos, cell.model->nq);
    request.time_limit = 2.0;
    request.seed = k;
    const MotionPlanResult result = planner->Plan(request);
    solved += result.status == PlanStatus::kSolved;
    if (std::getenv("ECAIF_BENCH_VERBOSE") != nullptr) {
      std::fprintf(
          stderr, "%s move %zu: %s %.1f ms, %zu waypoints, |dq|max %.2f, start %s\n", robot.c_str(),
          k, PlanStatusName(result.status), 1000 * result.planning_time, result.waypoints.size(),
          (request.q_goal - request.q_start).cwiseAbs().maxCoeff(), result.message.c_str());
    }
    times.push_back(result.planning_time + result.simplify_time);
    search.push_back(result.planning_time);
    simplify.push_back(result.simplify_time);
    k = (k + 1) % moves.size();
  }
  auto median_ms = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : 1000 * v[v.size() / 2];
  };
  // the move's planning time: search plus simplification
  state.counters["median_ms"] = median_ms(times);
  state.counters["search_median_ms"] = median_ms(search);
  state.counters["simplify_median_ms"] = median_ms(simplify);
  state.counters["solved_rate"] =
      static_cast<double>(solved) / static_cast<double>(std::max<std::size_t>(1, times.size()));
  state.counters["moves"] = static_cast<double>(moves.size());
  state.counters["goals"] = static_cast<double>(goals.size());
}

BENCHMARK_CAPTURE(BM_TopDownIk, ur5e, std::string("ur5e"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TopDownIk, cobotta, std::string("cobotta"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanMove, ur5e, std::string("ur5e"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(50);
BENCHMARK_CAPTURE(BM_PlanMove, cobotta, std::string("cobotta"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(50);

}  // namespace
}  // namespace ecaif::sim

BENCHMARK_MAIN();
