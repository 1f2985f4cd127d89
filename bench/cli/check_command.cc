#include "bench/cli/check_command.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "scenarios/model_builder.h"
#include "scenarios/yaml_error.h"

namespace ecaif::bench {
namespace {

[[noreturn]] void Fail(const std::string& source, const YAML::Mark& mark, const std::string& what) {
  scenarios::ThrowYamlError<ExpectationError>(source, mark, what);
}

// Reads a number in [0, 1] from `node`.
double Share(const std::string& source, const YAML::Node& node, const std::string& where) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value) ||
      value < 0.0 || value > 1.0) {
    Fail(source, node.Mark(),
         where + ": expected a success rate in [0, 1], found '" +
             (node.IsScalar() ? node.Scalar() : std::string("a collection")) + "'");
  }
  return value;
}

// Returns the integer in summary cell (row, column), naming the file and record on error.
int IntegerCell(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string& text = table.rows[row][column];
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < 0) {
    throw CsvError(table.source + ": record " + std::to_string(row + 2) + ": column '" +
                   table.header[column] + "' is '" + text + "', expected a count >= 0");
  }
  return static_cast<int>(value);
}

}  // namespace

std::vector<SuccessBand> LoadExpectations(const std::filesystem::path& path) {
  const std::string source = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(source);
  } catch (const YAML::BadFile&) {
    throw ExpectationError(source + ": cannot be read (missing or not permitted)");
  } catch (const YAML::ParserException& e) {
    Fail(source, e.mark, "not valid YAML (" + e.msg + ")");
  }
  if (!root.IsMap()) Fail(source, root.Mark(), "expected a mapping with keys format and cases");
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key != "format" && key != "cases") {
      Fail(source, entry.first.Mark(), "unknown key '" + key + "', expected format or cases");
    }
  }
  if (!root["format"] || root["format"].as<std::string>("") != "ecaif-expect/1") {
    Fail(source, root["format"] ? root["format"].Mark() : root.Mark(),
         "expected format: ecaif-expect/1");
  }
  const YAML::Node cases = root["cases"];
  if (!cases || !cases.IsMap() || cases.size() == 0) {
    Fail(source, cases ? cases.Mark() : root.Mark(),
         "expected cases: a mapping from case name to bands");
  }
  std::vector<SuccessBand> bands;
  for (const auto& c : cases) {
    const std::string case_name = c.first.as<std::string>();
    if (!c.second.IsMap())
      Fail(source, c.second.Mark(), case_name + ": expected {ecaif: [min, max], aif: [min, max]}");
    for (const auto& a : c.second) {
      const std::string agent = a.first.as<std::string>();
      try {
        scenarios::ParseAgentKind(agent);
      } catch (const std::invalid_argument&) {
        Fail(source, a.first.Mark(),
             case_name + ": unknown agent '" + agent + "', expected ecaif or aif");
      }
      const std::string where = case_name + "." + agent;
      if (!a.second.IsSequence() || a.second.size() != 2) {
        Fail(source, a.second.Mark(), where + ": expected a band [min, max]");
      }
      SuccessBand band{case_name, agent, Share(source, a.second[0], where),
                       Share(source, a.second[1], where)};
      if (band.min > band.max) Fail(source, a.second.Mark(), where + ": expected min <= max");
      bands.push_back(band);
    }
  }
  return bands;
}

std::vector<CheckLine> CheckSuccessRates(const CsvTable& summary,
                                         const std::vector<SuccessBand>& bands,
                                         const std::string& condition) {
  const auto& header = summary.header;
  const bool has_condition = std::find(header.begin(), header.end(), "condition") != header.end();
  const std::size_t condition_column = has_condition ? summary.Column("condition") : 0;
  const std::size_t case_column = summary.Column("case");
  const std::size_t agent_column = summary.Column("agent");
  const std::size_t runs_column = summary.Column("runs");
  const std::size_t successes_column = summary.Column("successes");
  std::vector<CheckLine> lines;
  for (const SuccessBand& band : bands) {
    CheckLine line;
    line.band = band;
    for (std::size_t r = 0; r < summary.rows.size(); ++r) {
      if (summary.rows[r][case_column] != band.case_name ||
          summary.rows[r][agent_column] != band.agent ||
          (has_condition && summary.rows[r][condition_column] != condition))
        continue;
      line.runs = IntegerCell(summary, r, runs_column);
      line.successes = IntegerCell(summary, r, successes_column);
      if (line.successes > line.runs) {
        throw CsvError(summary.source + ": record " + std::to_string(r + 2) +
                       ": more successes than runs");
      }
      line.rate = WilsonInterval(line.successes, line.runs);
      // interval-aware: outside only when the whole interval misses the band
      const bool inside = line.runs > 0 && line.rate.high >= band.min && line.rate.low <= band.max;
      line.verdict = inside ? Verdict::kInside : Verdict::kOutside;
    }
    lines.push_back(line);
  }
  return lines;
}

std::string FormatCheck(const std::vector<CheckLine>& lines) {
  std::ostringstream out;
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%-8s %-6s %5s %7s  %-15s  %-13s  %s\n", "case", "agent",
                "runs", "rate", "95% interval", "band", "verdict");
  out << buffer;
  int inside = 0;
  for (const CheckLine& line : lines) {
    const char* verdict = line.verdict == Verdict::kInside    ? "ok"
                          : line.verdict == Verdict::kOutside ? "OUTSIDE"
                                                              : "MISSING";
    inside += line.verdict == Verdict::kInside;
    std::snprintf(buffer, sizeof buffer,
                  "%-8s %-6s %5d %6.1f%%  [%5.1f%%, %5.1f%%]  [%4.0f%%, %4.0f%%]  %s\n",
                  line.band.case_name.c_str(), line.band.agent.c_str(), line.runs,
                  100 * line.rate.rate, 100 * line.rate.low, 100 * line.rate.high,
                  100 * line.band.min, 100 * line.band.max, verdict);
    out << buffer;
  }
  // the plain closing line of test runners: bands kept, bands left or missing
  out << "check: " << inside << " passed, " << lines.size() - static_cast<std::size_t>(inside)
      << " failed\n";
  return out.str();
}

void AddCheckCommand(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<std::string>();
  auto expect = std::make_shared<std::string>();
  auto condition = std::make_shared<std::string>("default");
  CLI::App* command = app.add_subcommand("check",
                                         "Compare a run's success rates (DIR/summary.csv) with "
                                         "expected bands; exit 1 when one leaves its band");
  command->add_option("DIR", *dir, "Run folder with summary.csv")->required();
  command->add_option("--expect", *expect, "Expected bands (YAML, e.g. bench/expected.yaml)")
      ->required();
  command->add_option("--condition", *condition,
                      "The condition of a sweep whose rates are checked (default: default, the "
                      "run without a sweep)");
  command->callback([dir, expect, condition, &exit_code]() {
    try {
      const std::vector<SuccessBand> bands = LoadExpectations(*expect);
      const CsvTable summary = ReadCsvFile(std::filesystem::path(*dir) / "summary.csv");
      const std::vector<CheckLine> lines = CheckSuccessRates(summary, bands, *condition);
      std::cout << FormatCheck(lines);
      const bool all_inside = std::all_of(lines.begin(), lines.end(), [](const CheckLine& line) {
        return line.verdict == Verdict::kInside;
      });
      exit_code = all_inside ? 0 : 1;
    } catch (const std::runtime_error& e) {
      std::cerr << "ecaif check: " << e.what() << '\n';
      exit_code = 2;
    }
  });
}

}  // namespace ecaif::bench
