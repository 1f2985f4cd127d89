#include "bench/run/suite.h"

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <set>
#include <stdexcept>

#include "bench/output/output_files.h"
#include "bench/run/merge.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {
namespace {

// `message` led by the scenario file, unless it already starts with it ("FILE:LINE:COLUMN: ...")
std::string InFile(const std::string& file, const std::string& message) {
  if (message.rfind(file, 0) == 0) return message;
  return "scenario " + file + ": " + message;
}

// the scenario of `file` with the request's overrides (for its name and cases)
scenarios::Scenario LoadMember(const std::string& file, const BatchRequest& batch) {
  try {
    return scenarios::LoadScenario(file, batch.overrides);
  } catch (const scenarios::ScenarioError& e) {
    throw BatchInputError(InFile(file, e.what()));
  }
}

// the named cases that `s` has, in request order (all of them when none are named)
std::vector<std::string> CasesOf(const scenarios::Scenario& s,
                                 const std::vector<std::string>& named) {
  std::vector<std::string> cases;
  for (const std::string& name : named) {
    const bool has = std::any_of(s.cases.begin(), s.cases.end(),
                                 [&](const scenarios::Case& c) { return c.name == name; });
    if (has) cases.push_back(name);
  }
  return cases;
}

// a scenario name that cannot be a sub-folder of the suite folder
void CheckFolderName(const std::string& name, const std::string& file) {
  if (name == "figures" || name.find('/') != std::string::npos || name.empty() || name[0] == '.') {
    throw BatchInputError(InFile(file, "the scenario name '" + name +
                                           "' cannot name a sub-folder of the suite folder "
                                           "(figures/ holds the suite's figures)"));
  }
}

// the suite record of the suite folder `dir`; throws std::runtime_error when the suite is not
// complete
SuiteRecord ReadCompleteSuite(const std::string& dir) {
  SuiteRecord suite = ReadSuiteRecord(dir);
  if (suite.status != "complete") {
    throw std::runtime_error(dir + ": the suite is not complete (status '" + suite.status +
                             "'); complete it with ecaif bench --resume " + dir);
  }
  return suite;
}

// the suites of `dirs`, checked to be complete shards of one suite (std::runtime_error)
std::vector<SuiteRecord> ReadSuiteShards(const std::string& out_dir,
                                         const std::vector<std::string>& dirs) {
  if (IsSuiteFolder(out_dir)) throw std::runtime_error(out_dir + ": already holds a suite");
  std::vector<SuiteRecord> suites;
  for (const std::string& dir : dirs) {
    if (!IsSuiteFolder(dir)) {
      throw std::runtime_error(dir + ": expected a suite folder (suite.json) like " + dirs.front() +
                               ", found none");
    }
    suites.push_back(ReadCompleteSuite(dir));
    const SuiteRecord& suite = suites.back();
    const auto same = [](const SuiteMember& a, const SuiteMember& b) {
      return a.name == b.name && a.file == b.file && a.folder == b.folder;
    };
    if (!std::equal(suite.members.begin(), suite.members.end(), suites.front().members.begin(),
                    suites.front().members.end(), same)) {
      throw std::runtime_error(dir + ": expected the scenarios of " + dirs.front() +
                               " (names, files, folders), found others");
    }
  }
  return suites;
}

// the error of a --case `name` that no scenario file of the suite (`files`) has
BatchInputError CaseOfNoScenario(const std::string& name, const std::vector<std::string>& files) {
  std::string list;
  for (const std::string& file : files) list += (list.empty() ? "" : ", ") + file;
  return BatchInputError("--case: " + name + " is a case of no scenario of the suite (" + list +
                         ")");
}

}  // namespace

int MergeSuites(const std::string& out_dir, const std::vector<std::string>& dirs, std::ostream& out,
                std::ostream& err) {
  SuiteRecord merged;
  try {
    merged = ReadSuiteShards(out_dir, dirs).front();
  } catch (const std::exception& e) {
    err << "ecaif merge: " << e.what() << "\n";
    return 2;
  }
  for (SuiteMember& member : merged.members) {
    std::vector<std::string> parts;
    parts.reserve(dirs.size());
    for (const std::string& dir : dirs) {
      parts.push_back((std::filesystem::path(dir) / member.folder).string());
    }
    const std::string target = (std::filesystem::path(out_dir) / member.folder).string();
    if (const int code = MergeRuns(target, parts, out, err); code != 0) return code;
    member.request.shard = Shard{};
    member.request.out_dir = target;
  }
  try {
    WriteSuiteOutputs(out_dir, merged.members);
    merged.end_time = UtcTimestamp();
    WriteFileAtomically(std::filesystem::path(out_dir) / kSuiteFile, SuiteJson(merged));
  } catch (const std::exception& e) {
    err << "ecaif merge: " << e.what() << "\n";
    return 2;
  }
  out << "merged " << merged.members.size() << " scenarios of " << dirs.size()
      << " suite folders into " << out_dir << "\n";
  return 0;
}

std::vector<std::string> SuiteFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& path : paths) {
    if (std::filesystem::is_regular_file(path)) {
      files.push_back(path);
      continue;
    }
    if (!std::filesystem::is_directory(path)) {
      throw BatchInputError("SCENARIOS: " + path +
                            ": expected a scenario file or a folder of *.yaml files, found none");
    }
    std::vector<std::filesystem::path> found;
    for (const auto& entry : std::filesystem::directory_iterator(path)) {
      if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
        found.push_back(entry.path());
      }
    }
    if (found.empty()) {
      throw BatchInputError("SCENARIOS: " + path + ": expected *.yaml scenario files, found none");
    }
    std::sort(found.begin(), found.end(),
              [](const auto& a, const auto& b) { return a.filename() < b.filename(); });
    for (const auto& file : found) files.push_back(file.string());
  }
  return files;
}

std::vector<SuiteMember> ResolveSuite(const std::vector<std::string>& files,
                                      const BatchRequest& batch) {
  std::vector<SuiteMember> members;
  std::set<std::string> cases_found;
  for (const std::string& file : files) {
    const scenarios::Scenario s = LoadMember(file, batch);
    for (const SuiteMember& m : members) {
      if (m.name == s.name) {
        throw BatchInputError("two scenarios are named " + s.name + ": " + m.file + " and " + file +
                              " (a suite needs distinct names: they name its folders)");
      }
    }
    CheckFolderName(s.name, file);
    SuiteMember member;
    member.name = s.name;
    member.file = file;
    member.folder = s.name;
    member.request = batch;
    member.request.scenario_path = file;
    member.request.cases = CasesOf(s, batch.cases);
    if (!batch.cases.empty() && member.request.cases.empty()) continue;
    cases_found.insert(member.request.cases.begin(), member.request.cases.end());
    member.request.out_dir =
        batch.out_dir.empty() ? "" : (std::filesystem::path(batch.out_dir) / s.name).string();
    try {
      member.request.first_seed = ResolveBatch(member.request).first_seed;
    } catch (const BatchInputError& e) {
      throw BatchInputError(InFile(file, e.what()));
    }
    members.push_back(std::move(member));
  }
  for (const std::string& name : batch.cases) {
    if (cases_found.count(name) == 0) throw CaseOfNoScenario(name, files);
  }
  return members;
}

}  // namespace ecaif::bench
