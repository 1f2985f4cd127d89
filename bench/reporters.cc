#include "bench/reporters.h"

#include <openssl/evp.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include <mujoco/mujoco.h>
#include <ompl/config.h>
#include <nlohmann/json.hpp>

#include "bench/csv.h"
#include "bench/figures.h"
#include "bench/output_files.h"
#include "bench/statistics.h"
#include "scenarios/model_builder.h"

namespace ecaif::bench {

const char kEpisodesCsvHeader[] =
    "condition,case,agent,seed,success,timesteps,sim_time_s,wall_time_s,failures,object_route,"
    "final_target,slips,disturbances,noisy_observations,dropped_observations,failed,"
    "error_message";
const char kDecisionsCsvHeader[] =
    "condition,case,agent,seed,timestep,controller,action,sent,probability,G,latency_us,outcome";
const char kPlacementsCsvHeader[] = "condition,case,agent,where,count";
const char kSummaryCsvHeader[] =
    "condition,case,agent,runs,successes,success_rate,ci_low,ci_high,mean_timesteps,"
    "median_decision_us";

namespace {

using scenarios::DecisionRecord;
using scenarios::EpisodeResult;
using scenarios::Scenario;

std::string PaperAction(const Scenario& s, const scenarios::RobotAction& a) {
  return s.robots[static_cast<std::size_t>(a.robot)].name + "->" +
         scenarios::PointLabel(s.grid, a.point);
}

// "EC-AIF" / "AIF" for the figures
std::string AgentTitle(const std::string& agent) { return agent == "ecaif" ? "EC-AIF" : "AIF"; }

// the target a case ends with: its last set_target event's point, else its initial target
int FinalTarget(const scenarios::Case& c) {
  int target = c.target;
  for (const scenarios::Event& e : c.events) {
    if (e.kind == scenarios::EventKind::kSetTarget) target = e.point;
  }
  return target;
}

long ParseInteger(const std::string& text, const std::string& where) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || errno != 0 || *end != '\0') {
    throw std::runtime_error(where + ": expected an integer, found '" + text + "'");
  }
  return value;
}

double ParseReal(const std::string& text, const std::string& where) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || errno != 0 || *end != '\0') {
    throw std::runtime_error(where + ": expected a number, found '" + text + "'");
  }
  return value;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// the aggregates of one condition x case x agent
struct Group {
  std::string condition;
  std::string case_name;
  std::string agent;
  const scenarios::Case* scenario_case = nullptr;
  int runs = 0;
  int successes = 0;
  int completed = 0;  // episodes that did not fail
  long timesteps = 0;
  std::vector<double> latencies_us;
  std::vector<int> placements;          // per grid point
  std::vector<std::vector<int>> trace;  // [timestep][trace row]
};

// `text` with every line break replaced by a space (error messages stay on one CSV line)
std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

// the lines of `text` that end in '\n', without it
std::vector<std::string> CompleteLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  for (std::size_t end = text.find('\n'); end != std::string::npos;
       begin = end + 1, end = text.find('\n', begin)) {
    lines.push_back(text.substr(begin, end - begin));
  }
  return lines;
}

// the condition, case, agent and seed of a row of episodes.csv or decisions.csv (both start
// with them), parsed alone under `header`
std::string RowKey(const std::string& header, const std::string& line, const std::string& where) {
  const CsvTable table = ParseCsv(header + "\n" + line + "\n", where);
  const std::vector<std::string>& row = table.rows.at(0);
  return row[table.Column("condition")] + "|" + row[table.Column("case")] + "|" +
         row[table.Column("agent")] + "|" + row[table.Column("seed")];
}

std::string EpisodeKeyText(const BatchInfo& info, const EpisodeKey& key) {
  return info.conditions[static_cast<std::size_t>(key.condition_index)].name + "|" +
         info.cases[static_cast<std::size_t>(key.case_index)].name + "|" +
         scenarios::AgentKindName(key.agent) + "|" + std::to_string(key.seed);
}

}  // namespace

std::string Sha256Hex(const std::string& text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(text.data(), text.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 of the scenario failed (OpenSSL EVP_Digest)");
  }
  std::string hex;
  char byte[3];
  for (unsigned int i = 0; i < length; ++i) {
    std::snprintf(byte, sizeof(byte), "%02x", digest[i]);
    hex += byte;
  }
  return hex;
}

namespace {

// Debian's ompl/config.h leaves OMPL_VERSION empty; the numbers are always set
std::string OmplVersion() {
  if (*OMPL_VERSION != '\0') return OMPL_VERSION;
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

}  // namespace

std::string DecisionRows(const Scenario& s, const std::string& condition, const EpisodeResult& r) {
  std::string rows;
  const scenarios::EpisodeRecord& e = r.episode;
  for (const DecisionRecord& d : r.decisions) {
    rows += CsvField(condition) + "," + CsvField(e.case_name) + "," +
            scenarios::AgentKindName(e.agent) + "," + std::to_string(e.seed) + "," +
            std::to_string(d.timestep) + "," +
            s.robots[static_cast<std::size_t>(d.controller)].name + "," +
            CsvField(scenarios::ActionName(s, d.action)) + "," + (d.sent ? "1" : "0") + "," +
            CsvNumber(d.probability, 10) + "," + CsvNumber(d.G, 10) + "," +
            CsvNumber(d.latency_us, 6) + "," + scenarios::DecisionOutcomeName(d) + "\n";
  }
  return rows;
}

std::string EpisodeRow(const Scenario& s, const std::string& condition, const EpisodeResult& r,
                       const std::string& error) {
  const scenarios::EpisodeRecord& e = r.episode;
  const bool failed = !error.empty();
  return CsvField(condition) + "," + CsvField(e.case_name) + "," +
         scenarios::AgentKindName(e.agent) + "," + std::to_string(e.seed) + "," +
         (e.success ? "1" : "0") + "," + std::to_string(e.timesteps) + "," +
         CsvNumber(e.sim_time_s, 6) + "," + CsvNumber(e.wall_time_s, 6) + "," +
         std::to_string(e.failures) + "," + CsvField(scenarios::RouteText(s, e.object_route)) +
         "," + (failed ? "" : scenarios::PointLabel(s.grid, e.final_target)) + "," +
         std::to_string(e.slips) + "," + std::to_string(e.disturbances) + "," +
         std::to_string(e.noisy_observations) + "," + std::to_string(e.dropped_observations) + "," +
         (failed ? "1" : "0") + "," + CsvField(OneLine(error)) + "\n";
}

ConsoleReporter::ConsoleReporter(std::ostream& out, ConsoleDetail detail)
    : out_(out), detail_(detail) {}

void ConsoleReporter::Begin(const BatchInfo& info) {
  info_ = info;
  tallies_.clear();
  const scenarios::Scenario& s = info.scenario;
  const std::size_t to_run = info.episodes.size() - info.request.resume_done;
  out_ << "scenario " << s.name << " (" << s.source << "): " << to_run << " episodes";
  if (info.conditions.size() > 1) out_ << " in " << info.conditions.size() << " conditions";
  if (info.request.shard.count > 1) {
    out_ << " (shard " << ShardText(info.request.shard) << " of " << info.total_episodes << ")";
  }
  if (info.request.resume_done > 0) {
    out_ << " (resumed: " << info.request.resume_done << " already done)";
  }
  out_ << " on " << info.request.backend << ", " << info.threads
       << (info.threads == 1 ? " thread\n" : " threads\n");
}

void ConsoleReporter::Episode(const EpisodeReport& report) {
  const Scenario& s = info_.scenario;
  const scenarios::EpisodeRecord& e = report.result.episode;
  const std::string agent = scenarios::AgentKindName(e.agent);
  const std::string& condition =
      info_.conditions[static_cast<std::size_t>(info_.episodes[report.index].condition_index)].name;
  if (tallies_.empty() || tallies_.back().condition != condition ||
      tallies_.back().case_name != e.case_name || tallies_.back().agent != agent) {
    tallies_.push_back({condition, e.case_name, agent});
  }
  Tally& tally = tallies_.back();
  ++tally.runs;
  tally.successes += report.error.empty() && e.success ? 1 : 0;
  tally.failed += report.error.empty() ? 0 : 1;
  if (detail_ == ConsoleDetail::kTotals) return;
  if (info_.conditions.size() > 1) out_ << "[" << condition << "] ";
  out_ << e.case_name << " " << agent << " seed " << e.seed << ": ";
  if (!report.error.empty()) {
    out_ << "FAILED: " << report.error << "\n";
    return;
  }
  std::string trace;
  for (const DecisionRecord& d : report.result.decisions) {
    if (d.sent) trace += (trace.empty() ? "" : ", ") + PaperAction(s, d.action);
  }
  out_ << (e.success ? "success" : "no success") << " after " << e.timesteps
       << " timesteps; actions: " << (trace.empty() ? "(none)" : trace)
       << "; object route: " << scenarios::RouteText(s, e.object_route) << "\n";
  if (detail_ != ConsoleDetail::kDecisions) return;
  for (const DecisionRecord& d : report.result.decisions) {
    char line[256];
    std::snprintf(line, sizeof(line), "  tau %2d  %-10s %-20s %-8s p=%.4f  G=%9.4f  %s\n",
                  d.timestep, s.robots[static_cast<std::size_t>(d.controller)].name.c_str(),
                  scenarios::ActionName(s, d.action).c_str(), d.sent ? "sent" : "-", d.probability,
                  d.G, scenarios::DecisionOutcomeName(d).c_str());
    out_ << line;
  }
}

void ConsoleReporter::End(const BatchTotals& totals) {
  std::string condition;
  for (std::size_t i = 0; i < tallies_.size(); ++i) {
    const Tally& t = tallies_[i];
    if (i == 0 || t.condition != condition) {
      condition = t.condition;
      if (info_.conditions.size() > 1) out_ << "condition " << condition << "\n";
      out_ << "case    agent   runs  successes  rate    95% interval     failed\n";
    }
    const Proportion p = WilsonInterval(t.successes, t.runs);
    char line[160];
    std::snprintf(line, sizeof(line), "%-7s %-7s %4d  %9d  %5.1f%%  [%5.1f%%, %5.1f%%]  %6d\n",
                  t.case_name.c_str(), t.agent.c_str(), t.runs, t.successes, 100 * p.rate,
                  100 * p.low, 100 * p.high, t.failed);
    out_ << line;
  }
  out_ << totals.episodes << " episodes, " << totals.failed << " failed, "
       << CsvNumber(totals.wall_time_s, 4) << " s\n";
}

std::string PartialName(const std::string& csv_name) { return csv_name + ".partial"; }

PartialRun ScanPartialRun(const std::filesystem::path& dir, const BatchInfo& info) {
  // the partial files, or the final ones when a kill came between the final renames
  auto pick = [&](const std::string& name) {
    const std::filesystem::path partial = dir / PartialName(name);
    return std::filesystem::exists(partial) ? partial : dir / name;
  };
  const std::filesystem::path episodes_path = pick("episodes.csv");
  const std::filesystem::path decisions_path = pick("decisions.csv");
  // a run killed while it started may have no rows yet: nothing is done
  auto lines = [](const std::filesystem::path& path, const char* header) {
    if (!std::filesystem::exists(path)) return std::vector<std::string>{header};
    return CompleteLines(ReadFileText(path));
  };
  const std::vector<std::string> episode_lines = lines(episodes_path, kEpisodesCsvHeader);
  const std::vector<std::string> decision_lines = lines(decisions_path, kDecisionsCsvHeader);
  auto check_header = [](const std::vector<std::string>& lines, const std::filesystem::path& path,
                         const char* header) {
    if (lines.empty() || lines[0] != header) {
      throw std::runtime_error(path.string() + ":1: expected the header " + header +
                               (lines.empty() ? ", found none" : ", found '" + lines[0] + "'"));
    }
  };
  check_header(episode_lines, episodes_path, kEpisodesCsvHeader);
  check_header(decision_lines, decisions_path, kDecisionsCsvHeader);

  PartialRun run;
  run.episodes_csv = std::string(kEpisodesCsvHeader) + "\n";
  run.decisions_csv = std::string(kDecisionsCsvHeader) + "\n";
  std::vector<std::string> done;  // the keys of the complete episodes, in order
  for (std::size_t i = 1; i < episode_lines.size(); ++i) {
    const std::string where = episodes_path.string() + ":" + std::to_string(i + 1);
    const std::string key = RowKey(kEpisodesCsvHeader, episode_lines[i], where);
    if (done.size() >= info.episodes.size() ||
        key != EpisodeKeyText(info, info.episodes[done.size()])) {
      throw std::runtime_error(
          where + ": expected the episode " +
          (done.size() < info.episodes.size() ? EpisodeKeyText(info, info.episodes[done.size()])
                                              : std::string("(none: the batch is complete)")) +
          " (condition|case|agent|seed), found " + key + ": the folder holds another batch");
    }
    done.push_back(key);
    run.episodes_csv += episode_lines[i] + "\n";
  }
  run.episodes = done.size();
  // decisions come in episode order, before their episode's row
  std::size_t episode = 0;
  for (std::size_t i = 1; i < decision_lines.size(); ++i) {
    const std::string where = decisions_path.string() + ":" + std::to_string(i + 1);
    std::string key;
    try {
      key = RowKey(kDecisionsCsvHeader, decision_lines[i], where);
    } catch (const CsvError&) {
      break;  // a row of the interrupted episode
    }
    while (episode < done.size() && done[episode] != key) ++episode;
    if (episode == done.size()) break;  // the decisions of an episode that did not finish
    run.decisions_csv += decision_lines[i] + "\n";
  }
  return run;
}

FilesReporter::FilesReporter(std::filesystem::path dir, std::optional<PartialRun> resume)
    : dir_(std::move(dir)), resume_(std::move(resume)) {}

void FilesReporter::Begin(const BatchInfo& info) {
  info_ = info;
  std::filesystem::create_directories(dir_);
  scenario_yaml_ = scenarios::SaveScenario(info_.scenario);
  if (resume_) {
    episodes_ = resume_->episodes_csv;
    decisions_ = resume_->decisions_csv;
  } else {
    episodes_ = std::string(kEpisodesCsvHeader) + "\n";
    decisions_ = std::string(kDecisionsCsvHeader) + "\n";
    WriteFileAtomically(dir_ / "scenario.yaml", scenario_yaml_);
    ManifestCounts counts;
    counts.status = "running";
    WriteFileAtomically(dir_ / "manifest.json",
                        ManifestJson(info_, nullptr, counts, scenario_yaml_));
  }
  // the partial files hold exactly the rows kept so far, then grow by appending
  const std::string episodes_name = PartialName("episodes.csv");
  const std::string decisions_name = PartialName("decisions.csv");
  WriteFileAtomically(dir_ / decisions_name, decisions_);
  WriteFileAtomically(dir_ / episodes_name, episodes_);
  decisions_out_.open(dir_ / decisions_name, std::ios::binary | std::ios::app);
  episodes_out_.open(dir_ / episodes_name, std::ios::binary | std::ios::app);
  if (!decisions_out_ || !episodes_out_) {
    throw std::runtime_error((dir_ / episodes_name).string() + ": cannot be opened for appending");
  }
}

void FilesReporter::Append(std::ofstream& out, const std::string& name, const std::string& text) {
  out << text;
  out.flush();
  if (!out) throw std::runtime_error((dir_ / name).string() + ": cannot be written");
}

void FilesReporter::Episode(const EpisodeReport& report) {
  const std::string& condition =
      info_.conditions[static_cast<std::size_t>(info_.episodes[report.index].condition_index)].name;
  const std::string decisions =
      report.error.empty() ? DecisionRows(info_.scenario, condition, report.result) : "";
  const std::string episode = EpisodeRow(info_.scenario, condition, report.result, report.error);
  // decisions first: a complete episode row means that its decisions are on disk
  Append(decisions_out_, PartialName("decisions.csv"), decisions);
  Append(episodes_out_, PartialName("episodes.csv"), episode);
  decisions_ += decisions;
  episodes_ += episode;
}

void FilesReporter::End(const BatchTotals& totals) {
  // what derives from the rows, then the rows made final, then the manifest that completes the
  // folder
  episodes_out_.close();
  decisions_out_.close();
  const CsvTable episodes = ParseCsv(episodes_, (dir_ / "episodes.csv").string());
  const CsvTable decisions = ParseCsv(decisions_, (dir_ / "decisions.csv").string());
  WriteDerivedOutputs(info_.scenario, episodes, decisions, dir_);
  RenameAtomically(dir_ / PartialName("decisions.csv"), dir_ / "decisions.csv");
  RenameAtomically(dir_ / PartialName("episodes.csv"), dir_ / "episodes.csv");
  ManifestCounts counts;
  counts.episodes = episodes.rows.size();
  const std::size_t failed_column = episodes.Column("failed");
  for (const std::vector<std::string>& row : episodes.rows) {
    counts.failed += row[failed_column] == "0" ? 0 : 1;
  }
  counts.resumed = resume_ ? resume_->episodes : 0;
  WriteFileAtomically(dir_ / "manifest.json", ManifestJson(info_, &totals, counts, scenario_yaml_));
}

void WriteDerivedOutputs(const Scenario& s, const CsvTable& episodes, const CsvTable& decisions,
                         const std::filesystem::path& dir) {
  const std::size_t num_points = s.grid.points.size();
  // trace rows: the robots' moves in action order (Move(r, w) for w in reach(r)), then
  // "no motion" for a timestep in which every controller stopped
  std::vector<std::string> trace_labels;
  std::map<std::string, int> trace_row;
  for (std::size_t r = 0; r < s.robots.size(); ++r) {
    for (const int w : s.robots[r].reach) {
      const std::string label = scenarios::ActionName(s, {static_cast<int>(r), w});
      trace_row[label] = static_cast<int>(trace_labels.size());
      trace_labels.push_back(label);
    }
  }
  const int no_motion = static_cast<int>(trace_labels.size());
  trace_labels.push_back("no motion");

  // episodes.csv: one group per case x agent, in order of appearance
  std::vector<Group> groups;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> group_of;
  // run folders written before conditions existed have no condition column: one condition
  const auto condition_of = [](const CsvTable& table) {
    const auto& h = table.header;
    const bool has = std::find(h.begin(), h.end(), "condition") != h.end();
    return [has, column = has ? table.Column("condition")
                              : 0](const std::vector<std::string>& row) -> std::string {
      return has ? row[column] : "default";
    };
  };
  const auto e_condition = condition_of(episodes);
  const std::size_t e_case = episodes.Column("case");
  const std::size_t e_agent = episodes.Column("agent");
  const std::size_t e_seed = episodes.Column("seed");
  const std::size_t e_success = episodes.Column("success");
  const std::size_t e_timesteps = episodes.Column("timesteps");
  const std::size_t e_route = episodes.Column("object_route");
  const std::size_t e_failed = episodes.Column("failed");
  struct Run {
    std::size_t group;
    int timesteps;
  };
  using EpisodeId = std::tuple<std::string, std::string, std::string, std::string>;
  std::map<EpisodeId, Run> runs;  // completed episodes
  for (std::size_t i = 0; i < episodes.rows.size(); ++i) {
    const std::vector<std::string>& row = episodes.rows[i];
    const std::string where = episodes.source + ":" + std::to_string(i + 2);
    if (row[e_agent] != "ecaif" && row[e_agent] != "aif") {
      throw std::runtime_error(where + ": expected agent ecaif or aif, found '" + row[e_agent] +
                               "'");
    }
    const auto key = std::make_tuple(e_condition(row), row[e_case], row[e_agent]);
    auto found = group_of.find(key);
    if (found == group_of.end()) {
      Group g;
      g.condition = e_condition(row);
      g.case_name = row[e_case];
      g.agent = row[e_agent];
      for (const scenarios::Case& c : s.cases) {
        if (c.name == g.case_name) g.scenario_case = &c;
      }
      if (g.scenario_case == nullptr) {
        throw std::runtime_error(where + ": expected a case of scenario " + s.name + ", found '" +
                                 g.case_name + "'");
      }
      g.placements.assign(num_points, 0);
      g.trace.assign(static_cast<std::size_t>(g.scenario_case->T),
                     std::vector<int>(trace_labels.size(), 0));
      found = group_of.emplace(key, groups.size()).first;
      groups.push_back(std::move(g));
    }
    Group& g = groups[found->second];
    ++g.runs;
    if (ParseInteger(row[e_failed], where + ": failed") != 0) continue;
    g.successes += ParseInteger(row[e_success], where + ": success") != 0 ? 1 : 0;
    const long timesteps = ParseInteger(row[e_timesteps], where + ": timesteps");
    if (timesteps < 0 || timesteps > g.scenario_case->T) {
      throw std::runtime_error(where + ": expected timesteps in 0.." +
                               std::to_string(g.scenario_case->T) + ", found " +
                               std::to_string(timesteps));
    }
    ++g.completed;
    g.timesteps += timesteps;
    runs[{e_condition(row), row[e_case], row[e_agent], row[e_seed]}] = {
        found->second, static_cast<int>(timesteps)};
    // the route's points, each occurrence once (consecutive repeats are not in a route)
    std::size_t begin = 0;
    const std::string& route = row[e_route];
    while (!route.empty() && begin <= route.size()) {
      const std::size_t end = std::min(route.find(" -> ", begin), route.size());
      const std::string label = route.substr(begin, end - begin);
      const int point = scenarios::FindPoint(s.grid, label);
      if (point < 0) {
        throw std::runtime_error(where + ": expected a point of the grid in object_route, found '" +
                                 label + "'");
      }
      ++g.placements[static_cast<std::size_t>(point)];
      begin = end + 4;
    }
  }

  // decisions.csv: latencies per group, the sent action per episode and timestep
  const auto d_condition = condition_of(decisions);
  const std::size_t d_case = decisions.Column("case");
  const std::size_t d_agent = decisions.Column("agent");
  const std::size_t d_seed = decisions.Column("seed");
  const std::size_t d_timestep = decisions.Column("timestep");
  const std::size_t d_action = decisions.Column("action");
  const std::size_t d_sent = decisions.Column("sent");
  const std::size_t d_latency = decisions.Column("latency_us");
  std::map<EpisodeId, std::map<int, int>> sent;
  for (std::size_t i = 0; i < decisions.rows.size(); ++i) {
    const std::vector<std::string>& row = decisions.rows[i];
    const std::string where = decisions.source + ":" + std::to_string(i + 2);
    const auto found = group_of.find({d_condition(row), row[d_case], row[d_agent]});
    if (found == group_of.end()) {
      throw std::runtime_error(where + ": expected a condition, case and agent of episodes.csv, " +
                               "found " + d_condition(row) + " " + row[d_case] + " " +
                               row[d_agent]);
    }
    groups[found->second].latencies_us.push_back(ParseReal(row[d_latency], where + ": latency_us"));
    if (ParseInteger(row[d_sent], where + ": sent") == 0) continue;
    const auto action = trace_row.find(row[d_action]);
    if (action == trace_row.end()) {
      throw std::runtime_error(where + ": expected a sent Move action of the scenario, found '" +
                               row[d_action] + "'");
    }
    const long timestep = ParseInteger(row[d_timestep], where + ": timestep");
    sent[{d_condition(row), row[d_case], row[d_agent], row[d_seed]}][static_cast<int>(timestep)] =
        action->second;
  }
  for (const auto& [key, run] : runs) {
    Group& g = groups[run.group];
    const auto actions = sent.find(key);
    for (int t = 0; t < run.timesteps; ++t) {
      int row = no_motion;
      if (actions != sent.end()) {
        const auto a = actions->second.find(t);
        if (a != actions->second.end()) row = a->second;
      }
      ++g.trace[static_cast<std::size_t>(t)][static_cast<std::size_t>(row)];
    }
  }

  // placements.csv and summary.csv
  std::string placements = std::string(kPlacementsCsvHeader) + "\n";
  std::string summary = std::string(kSummaryCsvHeader) + "\n";
  std::vector<RateBar> bars;
  for (const Group& g : groups) {
    for (std::size_t w = 0; w < num_points; ++w) {
      placements += CsvField(g.condition) + "," + CsvField(g.case_name) + "," + g.agent + "," +
                    scenarios::PointLabel(s.grid, static_cast<int>(w)) + "," +
                    std::to_string(g.placements[w]) + "\n";
    }
    const Proportion p = WilsonInterval(g.successes, g.runs);
    const double mean_timesteps =
        g.completed > 0 ? static_cast<double>(g.timesteps) / g.completed : 0.0;
    summary += CsvField(g.condition) + "," + CsvField(g.case_name) + "," + g.agent + "," +
               std::to_string(g.runs) + "," + std::to_string(g.successes) + "," +
               CsvNumber(p.rate, 6) + "," + CsvNumber(p.low, 6) + "," + CsvNumber(p.high, 6) + "," +
               CsvNumber(mean_timesteps, 6) + "," + CsvNumber(Median(g.latencies_us), 6) + "\n";
    bars.push_back({g.case_name, AgentTitle(g.agent), p.rate, p.low, p.high});
  }
  WriteFileAtomically(dir / "placements.csv", placements);
  WriteFileAtomically(dir / "summary.csv", summary);

  // figures: a heatmap and a trace per group, one success chart per condition; conditions are
  // named in files and titles only when there is a sweep
  std::vector<std::string> conditions;  // in order of appearance
  for (const Group& g : groups) {
    if (std::find(conditions.begin(), conditions.end(), g.condition) == conditions.end()) {
      conditions.push_back(g.condition);
    }
  }
  const bool named =
      conditions.size() > 1 || (conditions.size() == 1 && conditions[0] != "default");
  auto prefix = [&](const std::string& condition) {
    const auto n = std::find(conditions.begin(), conditions.end(), condition) - conditions.begin();
    return named ? "c" + std::to_string(n + 1) + "_" : std::string();
  };
  auto title_prefix = [&](const std::string& condition) {
    return named ? "[" + condition + "] " : std::string();
  };
  const std::filesystem::path figures = dir / "figures";
  std::filesystem::create_directories(figures);
  std::vector<GridCell> cells;
  for (std::size_t w = 0; w < num_points; ++w) {
    cells.push_back({scenarios::PointLabel(s.grid, static_cast<int>(w)), s.grid.points[w].xy[0],
                     s.grid.points[w].xy[1]});
  }
  for (const Group& g : groups) {
    const std::string stem = prefix(g.condition) + g.case_name + "_" + g.agent;
    const std::string name = title_prefix(g.condition) + g.case_name + " " + AgentTitle(g.agent);
    const std::string runs_text =
        std::to_string(g.completed) + (g.completed == 1 ? " run" : " runs");
    HeatmapFigure heatmap;
    heatmap.title = name + ": object placements, " + runs_text;
    heatmap.cells = cells;
    heatmap.counts = g.placements;
    heatmap.target = FinalTarget(*g.scenario_case);
    WriteHeatmap(heatmap, figures / ("heatmap_" + stem + ".png"));
    ActionTraceFigure trace;
    trace.title = name + ": sent action per timestep, " + runs_text;
    trace.actions = trace_labels;
    trace.counts = g.trace;
    trace.runs = g.completed;
    WriteActionTrace(trace, figures / ("trace_" + stem + ".png"));
  }
  for (std::size_t k = 0; k < conditions.size(); ++k) {
    int most_runs = 0;
    std::vector<RateBar> condition_bars;
    for (std::size_t i = 0; i < groups.size(); ++i) {
      if (groups[i].condition != conditions[k]) continue;
      most_runs = std::max(most_runs, groups[i].runs);
      condition_bars.push_back(bars[i]);
    }
    const std::string file = named ? "success_c" + std::to_string(k + 1) + ".png" : "success.png";
    WriteSuccessChart(title_prefix(conditions[k]) + "Success rate per case, " +
                          std::to_string(most_runs) + " seeds",
                      condition_bars, figures / file);
  }
}

void PrepareOutputDir(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw std::runtime_error(dir.string() + ": cannot be written (" + error.message() + ")");
  }
  const std::filesystem::path probe = TemporaryPathFor(dir / ".probe");
  {
    std::ofstream out(probe);
    if (!out) {
      throw std::runtime_error(dir.string() + ": cannot be written (" + std::strerror(errno) + ")");
    }
  }
  std::filesystem::remove(probe, error);
}

std::string ManifestJson(const BatchInfo& info, const BatchTotals* totals,
                         const ManifestCounts& counts, const std::string& scenario_yaml) {
  const BatchRequest& request = info.request;
  nlohmann::ordered_json m;
  m["status"] = counts.status;
  m["ecaif_version"] = ECAIF_VERSION;
  m["git_commit"] = ECAIF_GIT_COMMIT;
  m["git_dirty"] = ECAIF_GIT_DIRTY != 0;
  m["mujoco_version"] = mj_versionString();
  m["ompl_version"] = OmplVersion();
  m["scenario"] = {{"name", info.scenario.name},
                   {"path", info.scenario.source},
                   {"request_path", request.scenario_path},
                   {"overrides", request.overrides},
                   {"resolved_file", "scenario.yaml"},
                   {"sha256", Sha256Hex(scenario_yaml)}};
  m["arguments"] = request.arguments;
  m["backend"] = request.backend;
  std::vector<std::string> cases;
  std::vector<std::string> agents;
  std::vector<std::string> conditions;
  for (const scenarios::Case& c : info.cases) cases.push_back(c.name);
  for (scenarios::AgentKind a : info.agents) agents.push_back(scenarios::AgentKindName(a));
  for (const Condition& c : info.conditions) conditions.push_back(c.name);
  m["cases"] = cases;
  m["agents"] = agents;
  m["conditions"] = conditions;
  m["first_seed"] = info.first_seed;
  m["seeds"] = request.seeds;
  m["shard"] = ShardText(request.shard);
  m["total_episodes"] = info.total_episodes;
  // what --resume needs to run the same batch again (paths absolute)
  std::vector<std::string> request_agents;
  for (scenarios::AgentKind a : request.agents) request_agents.push_back(AgentKindName(a));
  m["request"] = {{"scenario_path",
                   info.scenario.source.empty() ? request.scenario_path : info.scenario.source},
                  {"overrides", request.overrides},
                  {"cases", request.cases},
                  {"agents", request_agents},
                  {"backend", request.backend},
                  {"first_seed", info.first_seed},
                  {"seeds", request.seeds},
                  {"threads", request.threads},
                  {"shard", ShardText(request.shard)},
                  {"sweep_path",
                   request.sweep_path.empty()
                       ? std::string()
                       : std::filesystem::absolute(request.sweep_path).lexically_normal().string()},
                  {"episode_time_limit_s", request.episode_time_limit_s},
                  {"frames", request.frames}};
  m["episodes"] = counts.episodes;
  m["failed_episodes"] = counts.failed;
  m["resumed_episodes"] = counts.resumed;
  m["threads"] = info.threads;
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  struct utsname uts {};
  std::string uname_text;
  if (uname(&uts) == 0) {
    uname_text =
        std::string(uts.sysname) + " " + uts.release + " " + uts.version + " " + uts.machine;
  }
  m["machine"] = {
      {"hostname", host}, {"nproc", std::thread::hardware_concurrency()}, {"uname", uname_text}};
  m["start_time"] = info.start_time;
  m["end_time"] = totals != nullptr ? totals->end_time : std::string();
  m["wall_time_s"] = totals != nullptr ? totals->wall_time_s : 0.0;
  return m.dump(2) + "\n";
}

RunManifest ReadRunManifest(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "manifest.json";
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(ReadFileText(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": expected a manifest (JSON), " + e.what());
  }
  RunManifest manifest;
  BatchRequest& request = manifest.request;
  const std::string where = path.string() + ": request.";
  try {
    manifest.status = m.at("status").get<std::string>();
    const nlohmann::json& r = m.at("request");
    request.scenario_path = r.at("scenario_path").get<std::string>();
    request.overrides = r.at("overrides").get<std::vector<std::string>>();
    request.cases = r.at("cases").get<std::vector<std::string>>();
    request.agents.clear();
    for (const std::string& a : r.at("agents").get<std::vector<std::string>>()) {
      request.agents.push_back(a == "aif" ? scenarios::AgentKind::kBaseline
                                          : scenarios::AgentKind::kEcaif);
    }
    request.backend = r.at("backend").get<std::string>();
    request.first_seed = r.at("first_seed").get<std::uint64_t>();
    request.seeds = r.at("seeds").get<int>();
    request.threads = r.at("threads").get<int>();
    try {
      request.shard = ParseShard(r.at("shard").get<std::string>());
    } catch (const BatchInputError& e) {
      throw std::runtime_error(where + "shard: " + e.what());
    }
    request.sweep_path = r.at("sweep_path").get<std::string>();
    request.episode_time_limit_s = r.at("episode_time_limit_s").get<double>();
    request.frames = r.at("frames").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where.substr(0, where.size() - 1) + ": " + e.what());
  }
  request.out_dir = dir.string();
  return manifest;
}

std::vector<std::string> ProcessArguments() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> arguments;
  std::string argument;
  while (std::getline(in, argument, '\0')) arguments.push_back(argument);
  return arguments;
}

}  // namespace ecaif::bench
