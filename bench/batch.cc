#include "bench/batch.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <utility>

#include "bench/frames.h"
#include "scenarios/mujoco_world.h"
#include "scenarios/symbolic_world.h"

namespace ecaif::bench {
namespace {

using Clock = std::chrono::steady_clock;
using scenarios::AgentKind;

constexpr auto kProgressInterval = std::chrono::milliseconds(100);

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::unique_ptr<scenarios::World> MakeWorld(const BatchRequest& request,
                                            const scenarios::Scenario& scenario) {
  if (request.make_world) return request.make_world(scenario);
  if (request.backend == "mujoco") return std::make_unique<scenarios::MujocoWorld>(scenario);
  return std::make_unique<scenarios::SymbolicWorld>(scenario);
}

// "1m05s" / "42s"
std::string Duration(double seconds) {
  const long s = std::lround(seconds);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ldh%02ldm", s / 3600, s / 60 % 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof(buffer), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%lds", s);
  }
  return buffer;
}

void WriteProgress(std::ostream& out, std::size_t done, std::size_t total, double elapsed_s) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  char line[160];
  std::snprintf(line, sizeof(line), "\r%zu/%zu episodes  %.1f/s  eta %s   ", done, total, rate,
                Duration(eta).c_str());
  out << line << std::flush;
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

  // cases: the request's order, else the scenario's
  if (request.cases.empty()) info.cases = s.cases;
  for (const std::string& name : request.cases) {
    for (const scenarios::Case& c : info.cases) {
      if (c.name == name) throw BatchInputError("--case: " + name + " is given twice");
    }
    try {
      info.cases.push_back(scenarios::FindCase(s, name));
    } catch (const scenarios::ScenarioError& e) {
      throw BatchInputError(std::string("--case: ") + e.what());
    }
  }
  // agents: EC-AIF first
  for (AgentKind kind : {AgentKind::kEcaif, AgentKind::kBaseline}) {
    const auto n = std::count(request.agents.begin(), request.agents.end(), kind);
    if (n > 1) {
      throw BatchInputError(std::string("--agent: ") + scenarios::AgentKindName(kind) +
                            " is given twice");
    }
    if (n == 1) info.agents.push_back(kind);
  }
  if (info.agents.empty())
    throw BatchInputError("--agent: expected ecaif, aif or both, found none");
  if (request.backend != "symbolic" && request.backend != "mujoco") {
    throw BatchInputError("--backend: expected symbolic or mujoco, found '" + request.backend +
                          "'");
  }
  if (request.seeds < 1) {
    throw BatchInputError("--seeds: expected an integer >= 1, found " +
                          std::to_string(request.seeds));
  }
  if (request.threads < 1) {
    throw BatchInputError("--threads: expected an integer >= 1, found " +
                          std::to_string(request.threads));
  }
  if (request.frames && (request.backend != "mujoco" || request.make_world)) {
    throw BatchInputError("--frames: rendered frames need --backend mujoco");
  }
  if (request.frames && request.out_dir.empty()) {
    throw BatchInputError("--frames: rendered frames need --out DIR");
  }

  // the episodes in canonical order
  info.first_seed = request.first_seed.value_or(s.seed);
  for (std::size_t c = 0; c < info.cases.size(); ++c) {
    for (AgentKind kind : info.agents) {
      for (int k = 0; k < request.seeds; ++k) {
        info.episodes.push_back(
            {static_cast<int>(c), kind, info.first_seed + static_cast<std::uint64_t>(k)});
      }
    }
  }
  info.threads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(request.threads), info.episodes.size()));
  return info;
}

std::string UtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

BatchTotals RunBatch(const BatchRequest& request, const std::vector<Reporter*>& reporters,
                     std::ostream* progress) {
  // inputs, the models (read-only, shared by the workers) and one world per worker, built here
  // one after another so that a scene that does not load is bad input
  BatchInfo info = ResolveBatch(request);
  const scenarios::Scenario& scenario = info.scenario;
  std::vector<scenarios::CaseModels> models;  // [case * agents + agent]
  for (const scenarios::Case& c : info.cases) {
    for (AgentKind kind : info.agents) {
      models.push_back(scenarios::BuildCaseModels(scenario, c, kind));
    }
  }
  std::vector<std::unique_ptr<scenarios::World>> worlds;
  try {
    for (int w = 0; w < info.threads; ++w) worlds.push_back(MakeWorld(request, scenario));
  } catch (const std::exception& e) {
    throw BatchInputError(std::string("--backend ") + request.backend + ": " + e.what());
  }

  info.start_time = UtcTimestamp();
  const Clock::time_point start = Clock::now();
  for (Reporter* r : reporters) r->Begin(info);

  // the workers take episodes in canonical order and leave each result in its slot
  const std::size_t total = info.episodes.size();
  std::vector<std::optional<EpisodeReport>> slots(total);
  std::mutex mutex;
  std::mutex build_mutex;
  std::condition_variable finished;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  auto work = [&](std::unique_ptr<scenarios::World> world) {
    while (!stop) {
      const std::size_t i = next++;
      if (i >= total) break;
      const EpisodeKey& key = info.episodes[i];
      const scenarios::Case& c = info.cases[static_cast<std::size_t>(key.case_index)];
      const std::size_t agent = key.agent == info.agents.front() ? 0 : 1;
      EpisodeReport report;
      report.index = i;
      try {
        if (!world || !request.reuse_worlds) {
          // worlds are built one at a time (a scene loader need not be reentrant)
          std::lock_guard<std::mutex> lock(build_mutex);
          world = MakeWorld(request, scenario);
        }
        // the first seed of each case x agent records its motion when frames are asked for
        auto* mujoco = dynamic_cast<scenarios::MujocoWorld*>(world.get());
        const bool record = request.frames && mujoco != nullptr && key.seed == info.first_seed;
        if (mujoco != nullptr) mujoco->set_record_frames(record);
        report.result = scenarios::RunEpisode(
            scenario, c,
            models[static_cast<std::size_t>(key.case_index) * info.agents.size() + agent], key.seed,
            *world);
        if (record) {
          const std::string name = c.name + "_" + scenarios::AgentKindName(key.agent);
          const std::filesystem::path figures = std::filesystem::path(request.out_dir) / "figures";
          std::filesystem::create_directories(figures);
          WriteMotionSequence(mujoco->TakeFrames(), figures / ("frames_" + name + ".png"),
                              c.name + (key.agent == AgentKind::kEcaif ? " EC-AIF" : " AIF") +
                                  ", seed " + std::to_string(key.seed));
        }
      } catch (const std::exception& e) {
        report.error = *e.what() != '\0' ? e.what() : "unknown error";
      } catch (...) {
        report.error = "unknown error (not a std::exception)";
      }
      if (!report.error.empty()) {
        // a failed row; the world may be left in any state, so the next episode gets a new one
        report.result = scenarios::EpisodeResult{};
        report.result.episode.case_name = c.name;
        report.result.episode.agent = key.agent;
        report.result.episode.seed = key.seed;
        report.result.episode.final_target = c.target;
        world.reset();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        slots[i] = std::move(report);
      }
      finished.notify_one();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(worlds.size());
  for (auto& world : worlds) threads.emplace_back(work, std::move(world));

  // delivery in canonical order: wait for the next slot, whatever finished before it
  BatchTotals totals;
  Clock::time_point last_progress = start;
  try {
    for (std::size_t i = 0; i < total; ++i) {
      EpisodeReport report;
      {
        std::unique_lock<std::mutex> lock(mutex);
        finished.wait(lock, [&] { return slots[i].has_value(); });
        report = std::move(*slots[i]);
        slots[i].reset();
      }
      ++totals.episodes;
      if (!report.error.empty()) ++totals.failed;
      for (Reporter* r : reporters) r->Episode(report);
      // the progress line, at most ten times a second and always for the last episode
      const Clock::time_point now = Clock::now();
      if (progress != nullptr && (i + 1 == total || now - last_progress >= kProgressInterval)) {
        WriteProgress(*progress, i + 1, total, Seconds(now - start));
        last_progress = now;
      }
    }
  } catch (...) {
    stop = true;
    for (std::thread& t : threads) t.join();
    throw;
  }
  for (std::thread& t : threads) t.join();
  if (progress != nullptr) *progress << "\n" << std::flush;

  totals.wall_time_s = Seconds(Clock::now() - start);
  totals.end_time = UtcTimestamp();
  for (Reporter* r : reporters) r->End(totals);
  return totals;
}

}  // namespace ecaif::bench
