#include "bench/output/partial_run.h"

#include <algorithm>

#include <stdexcept>
#include <vector>

#include "bench/output/csv_schema.h"
#include "bench/output/csv_table.h"
#include "bench/output/output_files.h"
#include "scenarios/model_builder.h"

namespace ecaif::bench {
namespace {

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
  const bool trials = table.HasColumn("trial");
  return row[table.Column("condition")] + "|" + row[table.Column("case")] + "|" +
         row[table.Column("agent")] + "|" + row[table.Column("seed")] +
         (trials ? "|" + row[table.Column("trial")] : std::string());
}

// the key of an episode as RowKey makes it (with its trial when the batch has several)
std::string EpisodeKeyText(const BatchInfo& info, const EpisodeKey& key) {
  return info.conditions[static_cast<std::size_t>(key.condition_index)].name + "|" +
         info.cases[static_cast<std::size_t>(key.case_index)].name + "|" + key.agent + "|" +
         std::to_string(key.seed) +
         (info.request.trials > 1 ? "|" + std::to_string(key.trial) : std::string());
}

// the partial file of `name` in `dir`, or the final one when a kill came between the final
// renames
std::filesystem::path PickFile(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path partial = dir / PartialName(name);
  return std::filesystem::exists(partial) ? partial : dir / name;
}

// the complete lines of the file at `path`, checked to start with `header`; a missing file (a
// run killed while it started) holds the header alone
std::vector<std::string> CheckedLines(const std::filesystem::path& path,
                                      const std::string& header) {
  if (!std::filesystem::exists(path)) return {header};
  std::vector<std::string> lines = CompleteLines(ReadFileText(path));
  if (lines.empty() || lines[0] != header) {
    throw std::runtime_error(path.string() + ":1: expected the header " + header +
                             (lines.empty() ? ", found none" : ", found '" + lines[0] + "'"));
  }
  return lines;
}

// the error of an episode row at `where` whose key `key` is not the episode `next` of `info`
// (or comes after the last one): the folder holds another batch
std::runtime_error AnotherBatch(const std::string& where, const BatchInfo& info, std::size_t next,
                                const std::string& key) {
  return std::runtime_error(where + ": expected the episode " +
                            (next < info.episodes.size()
                                 ? EpisodeKeyText(info, info.episodes[next])
                                 : std::string("(none: the batch is complete)")) +
                            (info.request.trials > 1 ? " (condition|case|agent|seed|trial), found "
                                                     : " (condition|case|agent|seed), found ") +
                            key + ": the folder holds another batch");
}

// appends to `run` the episode rows of `lines` (from `path`), each the next episode of `info`,
// and returns their keys in order
std::vector<std::string> KeepEpisodes(const std::vector<std::string>& lines,
                                      const std::filesystem::path& path, const BatchInfo& info,
                                      const std::string& header, PartialRun& run) {
  std::vector<std::string> done;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = path.string() + ":" + std::to_string(i + 1);
    const std::string key = RowKey(header, lines[i], where);
    if (done.size() >= info.episodes.size() ||
        key != EpisodeKeyText(info, info.episodes[done.size()])) {
      throw AnotherBatch(where, info, done.size(), key);
    }
    done.push_back(key);
    run.episodes_csv += lines[i] + "\n";
  }
  return done;
}

// appends to `run` the decision rows of `lines` (from `path`) that belong to the episodes
// `done`; decisions come in episode order, before their episode's row
void KeepDecisions(const std::vector<std::string>& lines, const std::filesystem::path& path,
                   const std::string& header, const std::vector<std::string>& done,
                   PartialRun& run) {
  std::size_t episode = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = path.string() + ":" + std::to_string(i + 1);
    std::string key;
    try {
      key = RowKey(header, lines[i], where);
    } catch (const CsvError&) {
      break;  // a row of the interrupted episode
    }
    while (episode < done.size() && done[episode] != key) ++episode;
    if (episode == done.size()) break;  // the decisions of an episode that did not finish
    run.decisions_csv += lines[i] + "\n";
  }
}

}  // namespace

std::string PartialName(const std::string& csv_name) { return csv_name + ".partial"; }

PartialRun ScanPartialRun(const std::filesystem::path& dir, const BatchInfo& info) {
  const std::filesystem::path episodes_path = PickFile(dir, "episodes.csv");
  const std::filesystem::path decisions_path = PickFile(dir, "decisions.csv");
  const bool trials = info.request.trials > 1;
  const std::string episodes_header = WithTrialColumn(kEpisodesCsvHeader, "seed", trials);
  const std::string decisions_header = WithTrialColumn(kDecisionsCsvHeader, "seed", trials);
  const std::vector<std::string> episode_lines = CheckedLines(episodes_path, episodes_header);
  const std::vector<std::string> decision_lines = CheckedLines(decisions_path, decisions_header);
  PartialRun run;
  run.episodes_csv = episodes_header + "\n";
  run.decisions_csv = decisions_header + "\n";
  const std::vector<std::string> done =
      KeepEpisodes(episode_lines, episodes_path, info, episodes_header, run);
  run.episodes = done.size();
  KeepDecisions(decision_lines, decisions_path, decisions_header, done, run);
  return run;
}

}  // namespace ecaif::bench
