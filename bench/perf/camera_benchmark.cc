// Benchmark of the camera observer (sim/camera_observer.h) in the paper's cell at the default
// cameras and resolution (the cell's overhead and front cameras, 640 x 480), against the
// ground-truth observer of the same state. Run from the repository root:
//   build/bin/ecaif_camera_benchmark
// Rows: BM_CameraObservation (render both cameras, segment, back-project, fuse and snap: one
// observation of the objects, as MujocoWorld::Observe makes it for a new state),
// BM_CameraRender (one 640 x 480 render through OSMesa, as the observer renders), BM_RenderQuality
// (one render of the overhead camera with and without shadows, multisampling and the floor, at
// 640 and 320 pixels wide, and at coarser tessellations of the round shapes),
// BM_ColourSegmentation (FindColourBlob on
// one render) and BM_GroundTruthObservation (sim::Discretize). Wall time: OSMesa's rasteriser may
// use threads of its own.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "scenarios/scenario.h"
#include "sim/camera_observer.h"
#include "sim/observer.h"
#include "sim/render.h"
#include "worlds/mujoco_world.h"

namespace ecaif::scenarios {
namespace {

constexpr char kPaper[] = "scenarios/data/paper.yaml";

// the paper's cell with the camera observer, in S1a's initial state (seed 0)
worlds::MujocoWorld& World() {
  static worlds::MujocoWorld world(LoadScenario(kPaper, {"observer.kind=camera"}));
  return world;
}

sim::ObserverOptions Options(const Scenario& scenario) {
  sim::ObserverOptions options;
  options.tolerance = scenario.grid.tolerance;
  options.object_radius = scenario.grid.ObjectRadius();
  options.table_z = scenario.grid.table_z;
  return options;
}

void BM_CameraObservation(benchmark::State& state) {
  worlds::MujocoWorld& world = World();
  const Scenario scenario = LoadScenario(kPaper);
  const sim::WorldSnapshot snapshot = world.simulation().Observe();
  const sim::ObserverOptions options = Options(scenario);
  sim::CameraObserver& observer = *world.camera_observer();
  // the renderers are made at the first render: not timed
  observer.Observe(world.simulation().data(), snapshot, scenario.grid.points, {}, options);
  int seen = 0;
  for (auto _ : state) {
    const sim::GridObservation observation =
        observer.Observe(world.simulation().data(), snapshot, scenario.grid.points, {}, options);
    seen += observation.objects[0].has_value();
    benchmark::DoNotOptimize(observation);
  }
  state.counters["cameras"] = static_cast<double>(observer.cameras().size());
  state.counters["seen_rate"] = static_cast<double>(seen) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CameraObservation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CameraRender(benchmark::State& state) {
  worlds::MujocoWorld& world = World();
  sim::CameraObserver& observer = *world.camera_observer();
  observer.Render(world.simulation().data(), 0);
  for (auto _ : state) {
    sim::Image image = observer.Render(world.simulation().data(), 0);
    benchmark::DoNotOptimize(image.rgb.data());
  }
}
BENCHMARK(BM_CameraRender)->Unit(benchmark::kMillisecond)->UseRealTime();

// One render of the overhead camera at each setting: shadows (0/1), multisamples (0, 4), the
// image width (the height 3/4 of it), the floor (1: drawn, 0: left out as the camera observer
// leaves it) and the tessellation of the round shapes (slices and stacks, -1: the model's),
// to see what a render's time goes into.
void BM_RenderQuality(benchmark::State& state) {
  worlds::MujocoWorld& world = World();
  sim::RenderQuality quality;
  quality.shadows = state.range(0) != 0;
  quality.samples = static_cast<int>(state.range(1));
  quality.slices = static_cast<int>(state.range(4));
  quality.stacks = static_cast<int>(state.range(5));
  const int width = static_cast<int>(state.range(2));
  sim::Renderer renderer(world.simulation().model(), width, width * 3 / 4, quality);
  renderer.set_show_sites(false);
  if (state.range(3) == 0) renderer.set_hidden_geoms({"floor"});
  renderer.Render(world.simulation().data(), "overhead");
  for (auto _ : state) {
    sim::Image image = renderer.Render(world.simulation().data(), "overhead");
    benchmark::DoNotOptimize(image.rgb.data());
  }
}
BENCHMARK(BM_RenderQuality)
    ->ArgNames({"shadows", "samples", "width", "floor", "slices", "stacks"})
    ->Args({1, 4, 640, 1, -1, -1})
    ->Args({0, 4, 640, 1, -1, -1})
    ->Args({1, 0, 640, 1, -1, -1})
    ->Args({0, 0, 640, 1, -1, -1})
    ->Args({0, 0, 320, 1, -1, -1})
    ->Args({0, 0, 640, 0, -1, -1})
    ->Args({0, 0, 640, 0, 16, 8})
    ->Args({0, 0, 640, 0, 12, 6})
    ->Args({0, 0, 640, 0, 8, 4})
    ->Args({0, 0, 640, 0, 6, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ColourSegmentation(benchmark::State& state) {
  worlds::MujocoWorld& world = World();
  const sim::Image image = world.camera_observer()->Render(world.simulation().data(), 0);
  const Scenario scenario = LoadScenario(kPaper);
  const std::array<double, 4>& rgba = scenario.objects[0].rgba;
  for (auto _ : state) {
    const std::optional<sim::ColourBlob> blob =
        sim::FindColourBlob(image, {rgba[0], rgba[1], rgba[2]}, sim::ColourSegmentation());
    benchmark::DoNotOptimize(blob);
  }
}
BENCHMARK(BM_ColourSegmentation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GroundTruthObservation(benchmark::State& state) {
  worlds::MujocoWorld& world = World();
  const Scenario scenario = LoadScenario(kPaper);
  const sim::ObserverOptions options = Options(scenario);
  for (auto _ : state) {
    const sim::GridObservation observation =
        sim::Discretize(world.simulation().Observe(), scenario.grid.points, {}, options, nullptr);
    benchmark::DoNotOptimize(observation);
  }
}
BENCHMARK(BM_GroundTruthObservation)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace ecaif::scenarios

BENCHMARK_MAIN();
