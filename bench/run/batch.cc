#include "bench/run/batch.h"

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

#include "bench/run/episode_video.h"
#include "worlds/make_world.h"

namespace ecaif::bench {
namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kProgressInterval = std::chrono::milliseconds(100);

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::unique_ptr<scenarios::World> MakeWorld(const BatchRequest& request,
                                            const scenarios::Scenario& scenario) {
  if (request.make_world) return request.make_world(scenario);
  return worlds::MakeWorld(request.backend, scenario);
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

namespace {

// every condition x agent's plan (the models of every case), read-only and shared by the
// workers: [condition * agents + agent]
using Plans = std::vector<std::unique_ptr<agents::AgentPlan>>;
Plans BuildPlans(const BatchRequest& request, const BatchInfo& info) {
  agents::ProcessAgentOptions process_options;
  process_options.decision_timeout_s = request.agent_timeout_s;
  Plans plans;
  for (const Condition& condition : info.conditions) {
    for (const agents::AgentSpec& spec : info.agents) {
      plans.push_back(agents::MakeAgentPlan(spec, condition.scenario, info.cases, process_options));
    }
  }
  return plans;
}

// one worker's agents for the condition it runs (a worker never returns to an earlier condition:
// the canonical order has conditions outermost), made from the plans when first needed
struct WorkerAgents {
  int condition = -1;
  std::vector<std::unique_ptr<scenarios::Agent>> agents;
};

// conditions that differ only in agent settings share worlds: element k is the first condition
// whose scenario, agent settings aside, equals condition k's
std::vector<std::size_t> SharedWorlds(const BatchInfo& info) {
  std::vector<std::size_t> world_of(info.conditions.size());
  std::vector<std::string> world_text;
  for (std::size_t k = 0; k < info.conditions.size(); ++k) {
    scenarios::Scenario world_scenario = info.conditions[k].scenario;
    world_scenario.agent = scenarios::AgentSettings{};
    world_text.push_back(scenarios::SaveScenario(world_scenario));
    world_of[k] = static_cast<std::size_t>(
        std::find(world_text.begin(), world_text.end(), world_text.back()) - world_text.begin());
  }
  return world_of;
}

// one worker's worlds, by the index of the condition that owns them (SharedWorlds)
using Worlds = std::vector<std::unique_ptr<scenarios::World>>;

// one world per worker for the condition of the first episode to run, built now so that a scene
// that does not load is bad input; the others are built when first needed
std::vector<Worlds> FirstWorlds(const BatchRequest& request, const BatchInfo& info,
                                const std::vector<std::size_t>& world_of) {
  std::vector<Worlds> worlds(static_cast<std::size_t>(info.threads));
  try {
    const std::size_t first_world =
        request.resume_done < info.episodes.size()
            ? world_of[static_cast<std::size_t>(info.episodes[request.resume_done].condition_index)]
            : 0;
    for (Worlds& w : worlds) {
      w.resize(info.conditions.size());
      w[first_world] = MakeWorld(request, info.conditions[first_world].scenario);
    }
  } catch (const std::exception& e) {
    throw BatchInputError(std::string("--backend ") + request.backend + ": " + e.what());
  }
  return worlds;
}

// what a worker needs to run any episode of the batch
struct BatchPlan {
  const BatchRequest& request;
  const BatchInfo& info;
  const Plans& plans;
  const std::vector<std::size_t>& world_of;
  // (StartVideo only, from the workers)
  const std::vector<Reporter*>& reporters;
  // held while a world is built (a scene loader need not be reentrant)
  std::mutex& build_mutex;
};

// what a worker leaves for delivery: the episode's report, and its motion sequence when it
// recorded one
struct Delivery {
  EpisodeReport report;
  std::optional<EpisodeFrames> frames;
};

// the video of the episode `key` of case `c` when it is one the request records (one of the
// first video_seeds seeds of the first condition) and the world can render: its frames go to
// the sinks the reporters give for it; none otherwise, or when no reporter keeps videos
std::unique_ptr<EpisodeVideo> StartVideo(const BatchPlan& plan, const scenarios::Case& c,
                                         const EpisodeKey& key, scenarios::World& world) {
  const BatchRequest& request = plan.request;
  if (!request.video || key.condition_index != 0 || key.trial != 1 ||
      key.seed < plan.info.first_seed ||
      key.seed - plan.info.first_seed >= static_cast<std::uint64_t>(request.video_seeds)) {
    return nullptr;
  }
  scenarios::FrameSource* source = world.frames();
  if (source == nullptr) return nullptr;  // a world that cannot render
  EpisodeVideoInfo info;
  info.case_name = c.name;
  info.agent = key.agent;
  info.seed = key.seed;
  info.video_seeds = request.video_seeds;
  info.fps = kVideoFps;
  info.width = source->frame_size().width;
  info.height = source->frame_size().height;
  std::vector<std::unique_ptr<VideoSink>> sinks;
  for (Reporter* reporter : plan.reporters) {
    if (std::unique_ptr<VideoSink> sink = reporter->StartVideo(info)) {
      sinks.push_back(std::move(sink));
    }
  }
  if (sinks.empty()) return nullptr;
  return std::make_unique<EpisodeVideo>(*source, std::move(sinks), kVideoFps);
}

// makes `report` (of episode `i`, whose `error` and `error_cause` are set) the failed row of an
// episode that threw or did not run: only the case, agent, seed, trial and targets are kept
void MakeFailedRow(const BatchInfo& info, std::size_t i, EpisodeReport& report) {
  const EpisodeKey& key = info.episodes[i];
  const scenarios::Case& c = info.cases[static_cast<std::size_t>(key.case_index)];
  report.result = scenarios::EpisodeResult{};
  report.result.episode.case_name = c.name;
  report.result.episode.agent = key.agent;
  report.result.episode.seed = key.seed;
  report.result.episode.trial = key.trial;
  report.result.episode.final_targets = c.targets;
  report.result.episode.failure_cause = report.error_cause;
}

// the report of episode `i`, a trial that does not run because an earlier trial of its
// sequence threw
EpisodeReport SkippedTrial(const BatchInfo& info, std::size_t i) {
  EpisodeReport report;
  report.index = i;
  report.error = "not run: an earlier trial of seed " + std::to_string(info.episodes[i].seed) +
                 " failed, and its agent was made anew, without what it had learned";
  MakeFailedRow(info, i, report);
  return report;
}

// runs episode `i` of the plan in the worker's `owned` worlds; an exception becomes the report's
// error, and the world it left in any state is dropped (the next episode gets a new one)
Delivery RunListedEpisode(const BatchPlan& plan, std::size_t i, Worlds& owned,
                          WorkerAgents& agents) {
  const BatchRequest& request = plan.request;
  const BatchInfo& info = plan.info;
  const EpisodeKey& key = info.episodes[i];
  const auto condition_index = static_cast<std::size_t>(key.condition_index);
  const scenarios::Case& c = info.cases[static_cast<std::size_t>(key.case_index)];
  const auto agent_index = static_cast<std::size_t>(key.agent_index);
  if (agents.condition != key.condition_index) {
    agents.agents.clear();
    agents.agents.resize(info.agents.size());
    agents.condition = key.condition_index;
  }
  std::unique_ptr<scenarios::Agent>& agent = agents.agents[agent_index];
  std::unique_ptr<scenarios::World>& world = owned[plan.world_of[condition_index]];
  Delivery delivery;
  EpisodeReport& report = delivery.report;
  report.index = i;
  try {
    if (!world || !request.reuse_worlds) {
      std::lock_guard<std::mutex> lock(plan.build_mutex);
      world = MakeWorld(request, info.conditions[plan.world_of[condition_index]].scenario);
    }
    // the first seed of each case x agent (of the first condition) records its motion when
    // frames are asked for
    const bool record =
        request.frames && key.seed == info.first_seed && condition_index == 0 && key.trial == 1;
    scenarios::FrameSource* frames = world->frames();
    if (frames != nullptr) frames->set_record_frames(record);
    scenarios::EpisodeOptions options;
    options.wall_time_limit_s = request.episode_time_limit_s;
    options.trial = key.trial;
    std::unique_ptr<EpisodeVideo> video = StartVideo(plan, c, key, *world);
    if (!agent) {
      agent = plan.plans[condition_index * info.agents.size() + agent_index]->MakeAgent();
    }
    report.result = scenarios::RunEpisode(info.conditions[condition_index].scenario, c, *agent,
                                          key.seed, *world, options);
    if (record && frames != nullptr) {
      std::vector<scenarios::WorldFrame> recorded = frames->TakeRecordedFrames();
      if (!recorded.empty()) {
        delivery.frames = EpisodeFrames{c.name, key.agent, key.seed, std::move(recorded)};
      }
    }
    if (video) video->Finish();
  } catch (const scenarios::AgentError& e) {
    report.error = e.what();
    report.error_cause = scenarios::FailureCause::kAgentError;
  } catch (const std::exception& e) {
    report.error = *e.what() != '\0' ? e.what() : "unknown error";
  } catch (...) {
    report.error = "unknown error (not a std::exception)";
  }
  if (!report.error.empty()) {
    MakeFailedRow(info, i, report);
    // the world and the agent are left in any state: the next episode gets new ones (a process
    // agent is restarted)
    world.reset();
    agent.reset();
    delivery.frames.reset();
  }
  return delivery;
}

// the results the workers leave for delivery, one slot per episode of the canonical list, and
// what the workers share: the next sequence of trials to take and the flag that stops them
struct Slots {
  Slots(std::size_t total, std::size_t first_sequence) : slots(total), next(first_sequence) {}

  // leaves the delivery of episode `i` and wakes the delivering thread
  void Put(std::size_t i, Delivery delivery) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      slots[i] = std::move(delivery);
    }
    finished.notify_one();
  }

  // waits for the delivery of episode `i` and takes it out of its slot
  Delivery Take(std::size_t i) {
    std::unique_lock<std::mutex> lock(mutex);
    finished.wait(lock, [&] { return slots[i].has_value(); });
    Delivery delivery = std::move(*slots[i]);
    slots[i].reset();
    return delivery;
  }

  std::vector<std::optional<Delivery>> slots;
  std::mutex mutex;
  std::condition_variable finished;
  std::atomic<std::size_t> next;
  std::atomic<bool> stop{false};
};

// one worker: takes whole sequences of trials until none is left or it is stopped, and leaves
// each episode's delivery in its slot. A sequence that an interrupted run left half delivered
// runs again from its first trial (its agent must learn again), and only the trials not yet
// delivered are kept; after a trial that failed, the sequence's later trials are skipped rows.
void RunWorker(const BatchPlan& plan, Slots& slots, Worlds owned) {
  const auto trials = static_cast<std::size_t>(plan.request.trials);
  const std::size_t sequences = plan.info.episodes.size() / trials;
  const std::size_t first = plan.request.resume_done;
  // the worker's agents live and end in its thread (a process agent's process with them)
  WorkerAgents agents;
  while (!slots.stop) {
    const std::size_t sequence = slots.next++;
    if (sequence >= sequences) break;
    bool failed = false;
    for (std::size_t i = sequence * trials; i < (sequence + 1) * trials && !slots.stop; ++i) {
      Delivery delivery = failed ? Delivery{SkippedTrial(plan.info, i), std::nullopt}
                                 : RunListedEpisode(plan, i, owned, agents);
      failed = failed || !delivery.report.error.empty();
      if (i < first) continue;
      slots.Put(i, std::move(delivery));
    }
  }
}

// hands the episodes from `first` on to the reporters in canonical order, each when its slot
// is filled whatever finished before it, and writes the progress line to `progress` (unless
// nullptr) at most ten times a second and always for the last episode; returns the counts
BatchTotals DeliverInOrder(Slots& slots, std::size_t first, const std::vector<Reporter*>& reporters,
                           std::ostream* progress, Clock::time_point start) {
  const std::size_t total = slots.slots.size();
  BatchTotals totals;
  Clock::time_point last_progress = start;
  for (std::size_t i = first; i < total; ++i) {
    const Delivery delivery = slots.Take(i);
    const EpisodeReport& report = delivery.report;
    ++totals.episodes;
    if (!report.error.empty()) ++totals.failed;
    if (delivery.frames) {
      for (Reporter* r : reporters) r->Frames(*delivery.frames);
    }
    for (Reporter* r : reporters) r->Episode(report);
    const Clock::time_point now = Clock::now();
    if (progress != nullptr && (i + 1 == total || now - last_progress >= kProgressInterval)) {
      WriteProgress(*progress, i + 1 - first, total - first, Seconds(now - start));
      last_progress = now;
    }
  }
  return totals;
}

}  // namespace

BatchTotals RunBatch(const BatchRequest& request, const std::vector<Reporter*>& reporters,
                     std::ostream* progress) {
  // inputs, the models and one world per worker, built here one after another so that a scene
  // that does not load is bad input
  BatchInfo info = ResolveBatch(request);
  const Plans plans = BuildPlans(request, info);
  const std::vector<std::size_t> world_of = SharedWorlds(info);
  std::vector<Worlds> worlds = FirstWorlds(request, info, world_of);

  info.start_time = UtcTimestamp();
  const Clock::time_point start = Clock::now();
  for (Reporter* r : reporters) r->Begin(info);

  // the workers take episodes in canonical order and leave each result in its slot
  const std::size_t first = request.resume_done;
  Slots slots(info.episodes.size(), first / static_cast<std::size_t>(request.trials));
  std::mutex build_mutex;
  const BatchPlan plan{request, info, plans, world_of, reporters, build_mutex};
  std::vector<std::thread> threads;
  threads.reserve(worlds.size());
  for (Worlds& w : worlds) {
    threads.emplace_back(
        [&plan, &slots](Worlds owned) { RunWorker(plan, slots, std::move(owned)); }, std::move(w));
  }

  BatchTotals totals;
  try {
    totals = DeliverInOrder(slots, first, reporters, progress, start);
  } catch (...) {
    slots.stop = true;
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
