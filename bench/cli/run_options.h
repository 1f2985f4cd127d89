#pragma once

// The options that `ecaif run` and `ecaif bench` share, and the parts of their requests that the
// command-line callbacks complete.

#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/cli/run_command.h"
#include "bench/output/console_reporter.h"
#include "bench/run/batch.h"

namespace ecaif::bench {

// Returns the agents of every --agent value (agents::ParseAgentList: names separated by commas,
// `both` (ecaif, aif), `all` (every built-in), NAME=exec:COMMAND). Expects values that
// AddAgentOptions's check accepted.
std::vector<agents::AgentSpec> AgentsOf(const std::vector<std::string>& values);

// Adds --agent (repeatable; see AgentsOf), stored in `agent` and checked, and --agent-timeout S
// (a process agent's time for each answer), stored in `timeout_s`.
// Returns the --agent option (its count() tells whether the command line gave one).
CLI::Option* AddAgentOptions(CLI::App* command, std::vector<std::string>& agent, double& timeout_s);

// Returns the stream for the progress line: stderr when it is a terminal and stdout does not
// share the terminal with per-episode lines (`detail` other than kTotals); else null.
std::ostream* ProgressStream(ConsoleDetail detail);

// Adds --skip-reach-check, which sets batch.check_reach to false.
void AddSkipReachCheckFlag(CLI::App* command, BatchRequest& batch);

// Adds --video and --video-seeds N (which implies --video).
void AddVideoOptions(CLI::App* command, BatchRequest& batch);

// Adds --shard K/N (its text into `shard`, parsed by FinishRequest), --sweep, --episode-timeout
// and --resume DIR.
void AddScaleOutOptions(CLI::App* command, RunRequest& request, std::string& shard);

// Completes `request` after parsing: the process's arguments, the --threads of a --resume
// (`threads`: the option, counted when given) and the parsed shard. Returns false after one line
// "ecaif COMMAND: --shard: ..." on stderr when the shard does not parse.
bool FinishRequest(RunRequest& request, const std::string& shard, const CLI::Option* threads);

}  // namespace ecaif::bench
