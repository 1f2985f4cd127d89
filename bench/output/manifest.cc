#include "bench/output/manifest.h"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include <mujoco/mujoco.h>
#include <ompl/config.h>
#include <nlohmann/json.hpp>

#include "bench/output/build_info.h"
#include "bench/output/output_files.h"
#include "bench/output/process_info.h"
#include "bench/output/sha256.h"
#include "scenarios/model_builder.h"

namespace ecaif::bench {
namespace {

// Debian's ompl/config.h leaves OMPL_VERSION empty; the numbers are always set
std::string OmplVersion() {
  if (*OMPL_VERSION != '\0') return OMPL_VERSION;
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

// A request field that manifests written before it existed lack: reading keeps its default.
template <typename T>
struct Defaulted {
  T& value;
};

// Calls `visit(key, field)` for every field of the manifest's "request", in file order: the one
// list that both ManifestJson (writing) and ReadRunManifest (reading) follow.
template <typename Visitor>
void VisitRequestFields(BatchRequest& request, Visitor&& visit) {
  visit("scenario_path", request.scenario_path);
  visit("overrides", request.overrides);
  visit("cases", request.cases);
  visit("agents", request.agents);
  visit("backend", request.backend);
  visit("first_seed", request.first_seed);
  visit("seeds", request.seeds);
  visit("trials", Defaulted<int>{request.trials});
  visit("threads", request.threads);
  visit("shard", request.shard);
  visit("sweep_path", request.sweep_path);
  visit("episode_time_limit_s", request.episode_time_limit_s);
  visit("frames", request.frames);
  visit("video", Defaulted<bool>{request.video});
  visit("video_seeds", Defaulted<int>{request.video_seeds});
  visit("check_reach", Defaulted<bool>{request.check_reach});
  visit("agent_timeout_s", Defaulted<double>{request.agent_timeout_s});
}

// Writes request fields into a JSON object: agents as agents::AgentSpecText (a built-in's name,
// or NAME=exec:COMMAND), the shard as "K/N".
struct RequestWriter {
  nlohmann::ordered_json& out;

  template <typename T>
  void operator()(const char* key, const T& value) const {
    out[key] = value;
  }
  void operator()(const char* key, const std::vector<agents::AgentSpec>& agents) const {
    std::vector<std::string> texts;
    texts.reserve(agents.size());
    for (const agents::AgentSpec& a : agents) texts.push_back(agents::AgentSpecText(a));
    out[key] = texts;
  }
  void operator()(const char* key, const std::optional<std::uint64_t>& seed) const {
    out[key] = seed.value_or(0);
  }
  void operator()(const char* key, const Shard& shard) const { out[key] = ShardText(shard); }
  template <typename T>
  void operator()(const char* key, const Defaulted<T>& field) const {
    out[key] = field.value;
  }
};

// Reads request fields from a JSON object; `where` ("FILE: request.") prefixes messages.
struct RequestReader {
  const nlohmann::json& in;
  const std::string& where;

  template <typename T>
  void operator()(const char* key, T& value) const {
    value = in.at(key).get<T>();
  }
  void operator()(const char* key, std::vector<agents::AgentSpec>& agents) const {
    agents.clear();
    for (const std::string& text : in.at(key).get<std::vector<std::string>>()) {
      try {
        agents.push_back(agents::ParseAgentSpec(text));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(where + key + ": " + e.what());
      }
    }
  }
  void operator()(const char* key, std::optional<std::uint64_t>& seed) const {
    seed = in.at(key).get<std::uint64_t>();
  }
  template <typename T>
  void operator()(const char* key, const Defaulted<T>& field) const {
    if (in.contains(key)) field.value = in.at(key).get<T>();
  }
  void operator()(const char* key, Shard& shard) const {
    try {
      shard = ParseShard(in.at(key).get<std::string>());
    } catch (const BatchInputError& e) {
      throw std::runtime_error(where + key + ": " + e.what());
    }
  }
};

// The request as the manifest records it: what --resume needs to run the same batch again
// (the resolved scenario's path and first seed, the sweep's path absolute).
BatchRequest RecordedRequest(const BatchInfo& info) {
  BatchRequest request = info.request;
  if (!info.scenario.source.empty()) request.scenario_path = info.scenario.source;
  request.first_seed = info.first_seed;
  if (!request.sweep_path.empty()) {
    request.sweep_path = std::filesystem::absolute(request.sweep_path).lexically_normal().string();
  }
  return request;
}

nlohmann::ordered_json MachineJson() {
  const MachineInfo machine = ReadMachineInfo();
  return {{"hostname", machine.hostname}, {"nproc", machine.nproc}, {"uname", machine.uname}};
}

}  // namespace

std::string ManifestJson(const BatchInfo& info, const BatchTotals* totals,
                         const ManifestCounts& counts, const std::string& scenario_yaml) {
  const BatchRequest& request = info.request;
  nlohmann::ordered_json m;
  m["status"] = counts.status;
  m["ecaif_version"] = ECAIF_VERSION;
  m["git_commit"] = BuildGitCommit();
  m["git_dirty"] = BuildGitDirty();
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
  std::vector<std::string> conditions;
  for (const scenarios::Case& c : info.cases) cases.push_back(c.name);
  for (const Condition& c : info.conditions) conditions.push_back(c.name);
  m["cases"] = cases;
  RequestWriter{m}("agents", info.agents);
  m["conditions"] = conditions;
  m["first_seed"] = info.first_seed;
  m["seeds"] = request.seeds;
  if (request.trials > 1) m["trials"] = request.trials;
  m["shard"] = ShardText(request.shard);
  m["total_episodes"] = info.total_episodes;
  m["request"] = RequestJson(RecordedRequest(info));
  m["episodes"] = counts.episodes;
  m["failed_episodes"] = counts.failed;
  m["resumed_episodes"] = counts.resumed;
  m["threads"] = info.threads;
  m["machine"] = MachineJson();
  m["start_time"] = info.start_time;
  m["end_time"] = totals != nullptr ? totals->end_time : std::string();
  m["wall_time_s"] = totals != nullptr ? totals->wall_time_s : 0.0;
  return m.dump(2) + "\n";
}

nlohmann::ordered_json RequestJson(const BatchRequest& request) {
  BatchRequest copy = request;
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  VisitRequestFields(copy, RequestWriter{json});
  return json;
}

BatchRequest RequestFromJson(const nlohmann::json& json, const std::string& where) {
  BatchRequest request;
  try {
    VisitRequestFields(request, RequestReader{json, where});
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where.substr(0, where.size() - 1) + ": " + e.what());
  }
  return request;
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
  const std::string where = path.string() + ": request.";
  try {
    manifest.status = m.at("status").get<std::string>();
    if (m.contains("scenario") && m["scenario"].contains("name")) {
      manifest.scenario_name = m["scenario"]["name"].get<std::string>();
    }
    manifest.request = RequestFromJson(m.at("request"), where);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where.substr(0, where.size() - 1) + ": " + e.what());
  }
  manifest.request.out_dir = dir.string();
  return manifest;
}

}  // namespace ecaif::bench
