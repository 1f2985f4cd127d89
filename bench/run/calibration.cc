#include "bench/run/calibration.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "agents/registry.h"
#include "bench/output/figures.h"
#include "bench/output/output_files.h"
#include "bench/run/reach_check.h"
#include "scenarios/episode_runner.h"
#include "scenarios/observation_model.h"
#include "worlds/mujoco_world.h"

namespace ecaif::bench {
namespace {

// one observation the agent got: per object the robot holding it, the true point and the
// camera's (-1: none)
struct Sample {
  std::vector<int> holders;
  std::vector<int> truth;
  std::vector<int> seen;
};

int PointOrNone(const std::optional<int>& point) { return point ? *point : -1; }

// The cell an agent acts on, recording what the camera and the ground truth say whenever the
// agent observes.
class RecordingCell final : public scenarios::AgentCell {
 public:
  RecordingCell(scenarios::AgentCell& cell, const worlds::MujocoWorld& world,
                std::vector<Sample>* samples)
      : cell_(cell), world_(world), samples_(samples) {}

  scenarios::WorldObservation Observe() override {
    scenarios::WorldObservation observed = cell_.Observe();
    // the world's own observation (the camera's, before any observation fault) and the truth
    const scenarios::WorldObservation camera = world_.Observe();
    const scenarios::WorldObservation truth = world_.GroundTruthObservation();
    Sample sample;
    sample.holders = world_.ObjectHolders();
    for (std::size_t o = 0; o < camera.objects.size(); ++o) {
      sample.truth.push_back(PointOrNone(truth.objects[o]));
      sample.seen.push_back(PointOrNone(camera.objects[o]));
    }
    samples_->push_back(std::move(sample));
    return observed;
  }
  scenarios::ActionResult Send(scenarios::DecisionRecord decision) override {
    return cell_.Send(std::move(decision));
  }
  void Record(scenarios::DecisionRecord decision) override { cell_.Record(std::move(decision)); }
  bool episode_over() const override { return cell_.episode_over(); }

 private:
  scenarios::AgentCell& cell_;
  const worlds::MujocoWorld& world_;
  std::vector<Sample>* samples_;
};

// An agent whose cell records (RecordingCell); otherwise the agent it wraps.
class RecordingAgent final : public scenarios::Agent {
 public:
  RecordingAgent(std::unique_ptr<scenarios::Agent> agent, const worlds::MujocoWorld& world)
      : agent_(std::move(agent)), world_(world) {}

  std::string name() const override { return agent_->name(); }
  void Reset(const scenarios::Case& c, std::uint64_t seed) override {
    samples.clear();
    agent_->Reset(c, seed);
  }
  void ResetTrial(const scenarios::Case& c, std::uint64_t seed, int trial) override {
    samples.clear();
    agent_->ResetTrial(c, seed, trial);
  }
  void Act(const scenarios::TimestepStart& start, scenarios::AgentCell& cell) override {
    RecordingCell recording(cell, world_, &samples);
    agent_->Act(start, recording);
  }
  void Finish(const scenarios::EpisodeRecord& episode) override { agent_->Finish(episode); }
  bool sees_true_state() const override { return agent_->sees_true_state(); }

  // the observations of the episode under way
  std::vector<Sample> samples;

 private:
  std::unique_ptr<scenarios::Agent> agent_;
  const worlds::MujocoWorld& world_;
};

ConfusionCounts EmptyCounts(std::size_t points) {
  return ConfusionCounts(points + 1, std::vector<std::int64_t>(points + 1, 0));
}

// one episode's tallies
struct EpisodeTally {
  bool ran = false;
  bool success = false;
  std::string error;
  std::array<ConfusionCounts, 3> phases;
  std::int64_t observations = 0;
};

void Tally(const std::vector<Sample>& samples, std::size_t points, EpisodeTally* tally) {
  for (ConfusionCounts& counts : tally->phases) counts = EmptyCounts(points);
  if (samples.empty()) return;
  const std::size_t objects = samples.front().truth.size();
  const auto index = [points](int point) {
    return point < 0 ? points : static_cast<std::size_t>(point);
  };
  for (std::size_t o = 0; o < objects; ++o) {
    std::vector<int> holders;
    holders.reserve(samples.size());
    for (const Sample& s : samples) holders.push_back(s.holders[o]);
    const std::vector<CalibrationPhase> phases = ObservationPhases(holders);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      ConfusionCounts& counts = tally->phases[static_cast<std::size_t>(phases[i])];
      ++counts[index(samples[i].truth[o])][index(samples[i].seen[o])];
      ++tally->observations;
    }
  }
}

}  // namespace

const char* CalibrationPhaseName(CalibrationPhase phase) {
  switch (phase) {
    case CalibrationPhase::kResting:
      return "resting";
    case CalibrationPhase::kInHand:
      return "in_hand";
    case CalibrationPhase::kHandover:
      return "handover";
  }
  return "unknown";
}

std::vector<CalibrationPhase> ObservationPhases(const std::vector<int>& holders) {
  const std::size_t n = holders.size();
  std::vector<CalibrationPhase> phases(n, CalibrationPhase::kResting);
  for (std::size_t i = 0; i < n; ++i) {
    if (holders[i] >= 0) phases[i] = CalibrationPhase::kInHand;
  }
  // every run of unheld observations between two different holders, with the observation before
  // it and the one after
  std::size_t i = 0;
  while (i < n) {
    if (holders[i] >= 0) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && holders[j] < 0) ++j;
    if (i > 0 && j < n && holders[i - 1] != holders[j]) {
      for (std::size_t k = i - 1; k <= j; ++k) phases[k] = CalibrationPhase::kHandover;
    }
    i = j;
  }
  return phases;
}

namespace {

// throws std::invalid_argument naming --seeds or --threads when one is < 1
void CheckCalibrationRequest(const CalibrationRequest& request) {
  if (request.seeds < 1) {
    throw std::invalid_argument("--seeds: expected an integer >= 1, found " +
                                std::to_string(request.seeds));
  }
  if (request.threads < 1) {
    throw std::invalid_argument("--threads: expected an integer >= 1, found " +
                                std::to_string(request.threads));
  }
}

// the plan of the agent that plays the episodes (--agent) for `cases`; throws
// std::invalid_argument naming --agent when it does not read
std::unique_ptr<agents::AgentPlan> CalibrationAgentPlan(const CalibrationRequest& request,
                                                        const scenarios::Scenario& scenario,
                                                        const std::vector<scenarios::Case>& cases) {
  agents::AgentSpec spec;
  try {
    spec = agents::ParseAgentSpec(request.agent);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--agent: ") + e.what());
  }
  return agents::MakeAgentPlan(spec, scenario, cases, agents::ProcessAgentOptions{});
}

// the episodes of a calibration (cases in order, seeds ascending: episode e is case
// e / seeds, seed first_seed + e % seeds) and their tallies, which the workers fill, each
// taking the next episode not yet taken
struct CalibrationEpisodes {
  CalibrationEpisodes(const scenarios::Scenario& scenario,
                      const std::vector<scenarios::Case>& cases, const agents::AgentPlan& plan,
                      std::size_t seeds, std::uint64_t first_seed, std::ostream* progress)
      : scenario(scenario),
        cases(cases),
        plan(plan),
        seeds(seeds),
        first_seed(first_seed),
        progress(progress),
        tallies(cases.size() * seeds) {}

  const scenarios::Scenario& scenario;
  const std::vector<scenarios::Case>& cases;
  const agents::AgentPlan& plan;
  std::size_t seeds;
  std::uint64_t first_seed;
  std::ostream* progress;  // "\rK/N episodes" after each episode; nullptr: none
  std::vector<EpisodeTally> tallies;
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  std::size_t done = 0;

  // one worker: runs episodes until none is left, each on its own MuJoCo world and agent,
  // reused from one episode to the next; an episode that throws counts for nothing and the
  // next one gets a new world and agent
  void Work() {
    const std::size_t total = tallies.size();
    const std::size_t points = scenario.grid.points.size();
    std::unique_ptr<worlds::MujocoWorld> world;
    std::unique_ptr<RecordingAgent> agent;
    for (std::size_t e = next++; e < total; e = next++) {
      const scenarios::Case& c = cases[e / seeds];
      const std::uint64_t seed = first_seed + e % seeds;
      EpisodeTally& tally = tallies[e];
      try {
        if (!world) {
          world = std::make_unique<worlds::MujocoWorld>(scenario);
          agent = std::make_unique<RecordingAgent>(plan.MakeAgent(), *world);
        }
        const scenarios::EpisodeResult episode =
            scenarios::RunEpisode(scenario, c, *agent, seed, *world);
        tally.ran = true;
        tally.success = episode.episode.success;
        Tally(agent->samples, points, &tally);
      } catch (const std::exception& error) {
        tally = EpisodeTally{};
        tally.error = c.name + " seed " + std::to_string(seed) + ": " + error.what();
        world.reset();
        agent.reset();
      }
      if (progress != nullptr) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        *progress << "\r" << ++done << "/" << total << " episodes" << std::flush;
      }
    }
  }
};

// adds the episodes' tallies into `result`: episodes, failures (and the first one's error),
// successes, observations and the confusion counts of each phase over `points` grid points
void SumTallies(const std::vector<EpisodeTally>& tallies, std::size_t points,
                CalibrationResult& result) {
  for (ConfusionCounts& counts : result.phases) counts = EmptyCounts(points);
  for (const EpisodeTally& tally : tallies) {
    ++result.episodes;
    if (!tally.ran) {
      ++result.failed;
      if (result.first_error.empty()) result.first_error = tally.error;
      continue;
    }
    if (tally.success) ++result.successes;
    result.observations += tally.observations;
    for (std::size_t p = 0; p < result.phases.size(); ++p) {
      for (std::size_t t = 0; t <= points; ++t) {
        for (std::size_t o = 0; o <= points; ++o) {
          result.phases[p][t][o] += tally.phases[p][t][o];
        }
      }
    }
  }
}

}  // namespace

CalibrationResult RunCalibration(const CalibrationRequest& request, std::ostream* progress) {
  CheckCalibrationRequest(request);
  std::vector<std::string> overrides = request.overrides;
  overrides.emplace_back("observer.kind=camera");
  CalibrationResult result;
  result.scenario = scenarios::LoadScenario(request.scenario_path, overrides);
  scenarios::Scenario& scenario = result.scenario;
  ResolveAutoReach(&scenario);
  std::vector<scenarios::Case> cases;
  if (request.cases.empty()) {
    cases = scenario.cases;
  } else {
    for (const std::string& name : request.cases) cases.push_back(FindCase(scenario, name));
  }
  const std::unique_ptr<agents::AgentPlan> plan = CalibrationAgentPlan(request, scenario, cases);

  const auto seeds = static_cast<std::size_t>(request.seeds);
  CalibrationEpisodes episodes(scenario, cases, *plan, seeds,
                               request.first_seed.value_or(scenario.seed), progress);
  const std::size_t total = episodes.tallies.size();
  const int threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(request.threads), std::max<std::size_t>(total, 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back([&episodes] { episodes.Work(); });
  episodes.Work();
  for (std::thread& t : pool) t.join();
  if (progress != nullptr) *progress << "\n";

  SumTallies(episodes.tallies, scenario.grid.points.size(), result);
  return result;
}

std::vector<std::vector<std::int64_t>> ModelCounts(const CalibrationResult& result) {
  const std::size_t points = result.scenario.grid.points.size();
  std::vector<std::vector<std::int64_t>> counts(points, std::vector<std::int64_t>(points + 1, 0));
  for (const ConfusionCounts& phase : result.phases) {
    for (std::size_t t = 0; t < points; ++t) {
      for (std::size_t o = 0; o <= points; ++o) counts[t][o] += phase[t][o];
    }
  }
  return counts;
}

void WriteCalibration(const CalibrationResult& result, const std::string& dir,
                      const std::string& description, double pseudo_count, double prior_count) {
  // the fit first: bad smoothing writes nothing
  const scenarios::ObservationModel model =
      scenarios::FitObservationModel(ModelCounts(result), pseudo_count, prior_count, description);
  const scenarios::Grid& grid = result.scenario.grid;
  const std::size_t points = grid.points.size();
  std::vector<std::string> labels;
  for (std::size_t p = 0; p < points; ++p) {
    labels.push_back(scenarios::PointLabel(grid, static_cast<int>(p)));
  }
  labels.emplace_back("none");
  PrepareOutputDir(dir);
  const std::filesystem::path folder(dir);
  std::string summary = "phase,observations,correct,other_point,none,no_true_point\n";
  std::array<std::int64_t, 5> all{};
  for (const CalibrationPhase phase : kAllCalibrationPhases) {
    const ConfusionCounts& counts = result.phases[static_cast<std::size_t>(phase)];
    const std::string name = CalibrationPhaseName(phase);
    std::string csv = "true";
    for (const std::string& label : labels) csv += "," + label;
    csv += "\n";
    std::array<std::int64_t, 5> row_sum{};
    for (std::size_t t = 0; t <= points; ++t) {
      csv += labels[t];
      for (std::size_t o = 0; o <= points; ++o) {
        const std::int64_t n = counts[t][o];
        csv += "," + std::to_string(n);
        row_sum[0] += n;
        if (t == points) {
          row_sum[4] += n;
        } else if (o == t) {
          row_sum[1] += n;
        } else if (o == points) {
          row_sum[3] += n;
        } else {
          row_sum[2] += n;
        }
      }
      csv += "\n";
    }
    WriteFileAtomically(folder / ("confusion_" + name + ".csv"), csv);
    summary += name;
    for (std::size_t k = 0; k < row_sum.size(); ++k) {
      summary += "," + std::to_string(row_sum[k]);
      all[k] += row_sum[k];
    }
    summary += "\n";
    ConfusionFigure figure;
    figure.title = result.scenario.name + ": the camera observer, " + name + " (" +
                   std::to_string(row_sum[0]) + " observations)";
    figure.row_labels = labels;
    figure.column_labels = labels;
    figure.row_title = "true point (ground truth)";
    figure.column_title = "observed point (camera)";
    for (const std::vector<std::int64_t>& row : counts) {
      figure.counts.emplace_back(row.begin(), row.end());
    }
    WriteConfusionMatrix(figure, folder / ("confusion_" + name + ".png"));
  }
  summary += "all";
  for (const std::int64_t n : all) summary += "," + std::to_string(n);
  summary += "\n";
  WriteFileAtomically(folder / "calibration.csv", summary);
  WriteFileAtomically(folder / "observation_model.yaml",
                      scenarios::SaveObservationModel(model, grid));
}

}  // namespace ecaif::bench
