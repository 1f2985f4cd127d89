#include "bench/cli/run_options.h"

#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <ostream>

#include "bench/output/process_info.h"

namespace ecaif::bench {

std::vector<agents::AgentSpec> AgentsOf(const std::vector<std::string>& values) {
  std::vector<agents::AgentSpec> specs;
  for (const std::string& value : values) {
    for (agents::AgentSpec& spec : agents::ParseAgentList(value)) specs.push_back(std::move(spec));
  }
  return specs;
}

CLI::Option* AddAgentOptions(CLI::App* command, std::vector<std::string>& agent,
                             double& timeout_s) {
  std::string list;
  for (const agents::BuiltinAgent& a : agents::BuiltinAgents()) {
    list += (list.empty() ? "" : ", ") + std::string(a.name);
  }
  CLI::Option* option = command->add_option(
      "--agent", agent,
      "agents, comma-separated (" + list +
          "), both (the default: ecaif,aif), all (the built-ins), or "
          "NAME=exec:COMMAND, a process speaking docs/agent-protocol.md (it takes "
          "the rest of the value; repeatable); default: a --sweep file's agents:, "
          "else both");
  // one value per --agent (a scenario file after it stays positional), each occurrence kept
  option->expected(1)->allow_extra_args(false)->multi_option_policy(
      CLI::MultiOptionPolicy::TakeAll);
  option->check([](const std::string& value) -> std::string {
    try {
      agents::ParseAgentList(value);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  });
  command->add_option("--agent-timeout", timeout_s,
                      "Seconds a process agent may take for each answer (default 60); past it "
                      "the episode fails with cause agent_error");
  return option;
}

std::ostream* ProgressStream(ConsoleDetail detail) {
  if (isatty(STDERR_FILENO) == 0) return nullptr;
  if (detail != ConsoleDetail::kTotals && isatty(STDOUT_FILENO) != 0) return nullptr;
  return &std::cerr;
}

// the flag that turns the reach check of --backend mujoco off (BatchRequest::check_reach)
void AddSkipReachCheckFlag(CLI::App* command, BatchRequest& batch) {
  command->add_flag_callback(
      "--skip-reach-check", [&batch] { batch.check_reach = false; },
      "With --backend mujoco: run even when the scenario's declared reach or keep-outs disagree "
      "with the physics of its cell (`ecaif reach SCENARIO` shows where)");
}

// --video and --video-seeds N (which implies --video)
void AddVideoOptions(CLI::App* command, BatchRequest& batch) {
  command->add_flag("--video", batch.video,
                    "With --backend mujoco: an MP4 video (H.264, " + std::to_string(kVideoFps) +
                        " frames per second of simulated time) of the first seed of each case x "
                        "agent, figures/video_<case>_<agent>.mp4");
  command->add_option_function<int>(
      "--video-seeds",
      [&batch](int seeds) {
        batch.video = true;
        batch.video_seeds = seeds;
      },
      "Record videos of the first N seeds of each case x agent (implies --video), "
      "figures/video_<case>_<agent>_seed<k>.mp4 when N > 1");
}

void AddScaleOutOptions(CLI::App* command, RunRequest& request, std::string& shard) {
  BatchRequest& batch = request.batch;
  command->add_option("--shard", shard,
                      "Run only shard K of N of the episode list (K/N, 1 <= K <= N); join the "
                      "shards' folders with `ecaif merge`");
  command->add_option("--sweep", batch.sweep_path,
                      "Sweep file (YAML, format ecaif-sweep/1): every combination of its agent./"
                      "faults. values is one condition");
  command->add_option("--episode-timeout", batch.episode_time_limit_s,
                      "Wall-clock limit per episode, s (default 0: none); a longer episode is a "
                      "failed row");
  command->add_option("--resume", request.resume_dir,
                      "Complete the interrupted run in DIR (its manifest's batch; for ecaif bench "
                      "also a suite folder: its suite.json's scenarios); other options but "
                      "--threads are ignored");
}

// the parts of the request the callbacks complete; false (after a message) on bad input
bool FinishRequest(RunRequest& request, const std::string& shard, const CLI::Option* threads) {
  request.batch.arguments = ProcessArguments();
  if (!request.resume_dir.empty() && threads->count() > 0) {
    request.resume_threads = request.batch.threads;
  }
  if (shard.empty()) return true;
  try {
    request.batch.shard = ParseShard(shard);
  } catch (const BatchInputError& e) {
    std::cerr << "ecaif " << request.command << ": " << e.what() << "\n";
    return false;
  }
  return true;
}

}  // namespace ecaif::bench
