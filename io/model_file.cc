#include "io/model_file.h"

#include <cmath>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/file.h"
#include "core/component_layout.h"
#include "core/layout_detection.h"
#include "core/sophisticated.h"

namespace ecaif::io {
namespace {

using nlohmann::json;

// Largest array (dense or sparse) a model file may declare, in entries: the paper's joint B is
// 3375 x 3375 x 20 = 2.3e8. The bound keeps index arithmetic far from overflow.
constexpr std::size_t kMaxTensorEntries = 10'000'000'000;
// Largest number of joint hidden states (prod of num_states).
constexpr std::size_t kMaxJointStates = 10'000'000;
// Largest number of controls of one factor.
constexpr std::size_t kMaxControls = 100'000;

// Reads JSON values with messages that name the file and the JSON path of the value.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  template <typename... Parts>
  [[noreturn]] void Fail(const std::string& path, const Parts&... parts) const {
    std::ostringstream message;
    message << source_ << ": " << path << ": ";
    (message << ... << parts);
    throw ModelFileError(message.str());
  }

  const json& Field(const json& object, const std::string& path, const std::string& key) const {
    if (!object.is_object()) Fail(path, "expected an object, found ", object.type_name());
    const auto it = object.find(key);
    if (it == object.end()) Fail(path, "missing key '", key, "'");
    return *it;
  }

  double Number(const json& value, const std::string& path) const {
    if (!value.is_number()) Fail(path, "expected a number, found ", value.type_name());
    const double x = value.get<double>();
    if (!std::isfinite(x)) Fail(path, "expected a finite number, found ", x);
    return x;
  }

  long Integer(const json& value, const std::string& path) const {
    if (!value.is_number_integer()) Fail(path, "expected an integer, found ", value.dump());
    return value.get<long>();
  }

  bool Boolean(const json& value, const std::string& path) const {
    if (!value.is_boolean()) Fail(path, "expected true or false, found ", value.dump());
    return value.get<bool>();
  }

  std::string String(const json& value, const std::string& path) const {
    if (!value.is_string()) Fail(path, "expected a string, found ", value.type_name());
    return value.get<std::string>();
  }

  const json& Array(const json& value, const std::string& path) const {
    if (!value.is_array()) Fail(path, "expected an array, found ", value.type_name());
    return value;
  }

  Eigen::VectorXd Vector(const json& value, const std::string& path) const {
    const json& array = Array(value, path);
    Eigen::VectorXd v(static_cast<Eigen::Index>(array.size()));
    for (std::size_t i = 0; i < array.size(); ++i) {
      v[static_cast<Eigen::Index>(i)] = Number(array[i], path + "[" + std::to_string(i) + "]");
    }
    return v;
  }

  std::vector<Eigen::VectorXd> Vectors(const json& value, const std::string& path) const {
    const json& array = Array(value, path);
    std::vector<Eigen::VectorXd> vectors;
    for (std::size_t i = 0; i < array.size(); ++i) {
      vectors.push_back(Vector(array[i], path + "[" + std::to_string(i) + "]"));
    }
    return vectors;
  }

  std::vector<int> Integers(const json& value, const std::string& path) const {
    const json& array = Array(value, path);
    std::vector<int> v;
    for (std::size_t i = 0; i < array.size(); ++i) {
      v.push_back(static_cast<int>(Integer(array[i], path + "[" + std::to_string(i) + "]")));
    }
    return v;
  }

  // An n-dimensional array as (shape, entries as (flat C-order index, value)).
  struct Tensor {
    std::vector<long> shape;
    std::vector<std::pair<std::size_t, double>> entries;
    std::size_t size() const {
      std::size_t n = 1;
      for (long d : shape) n *= static_cast<std::size_t>(d);
      return n;
    }
  };

  Tensor ReadTensor(const json& value, const std::string& path) const {
    Tensor tensor;
    const json& shape = Array(Field(value, path, "shape"), path + ".shape");
    if (shape.empty()) Fail(path + ".shape", "expected at least one dimension, found []");
    for (std::size_t d = 0; d < shape.size(); ++d) {
      const long n = Integer(shape[d], path + ".shape[" + std::to_string(d) + "]");
      if (n < 1)
        Fail(path + ".shape[" + std::to_string(d) + "]", "expected a size >= 1, found ", n);
      // both factors are at most kMaxTensorEntries, so the product cannot overflow
      if (static_cast<std::size_t>(n) > kMaxTensorEntries ||
          tensor.size() * static_cast<std::size_t>(n) > kMaxTensorEntries) {
        Fail(path + ".shape", "expected at most ", kMaxTensorEntries, " entries, found shape ",
             shape.dump());
      }
      tensor.shape.push_back(n);
    }
    const bool dense = value.contains("data");
    const bool sparse = value.contains("nonzeros");
    if (dense == sparse)
      Fail(path, "expected exactly one of 'data' (dense) or 'nonzeros' (sparse)");
    if (dense) {
      const json& data = Array(value["data"], path + ".data");
      if (data.size() != tensor.size()) {
        Fail(path + ".data", "expected ", tensor.size(), " entries for shape ", shape.dump(),
             ", found ", data.size());
      }
      for (std::size_t i = 0; i < data.size(); ++i) {
        const double x = Number(data[i], path + ".data[" + std::to_string(i) + "]");
        if (x != 0.0) tensor.entries.emplace_back(i, x);
      }
      return tensor;
    }
    const json& nonzeros = Array(value["nonzeros"], path + ".nonzeros");
    for (std::size_t k = 0; k < nonzeros.size(); ++k) {
      const std::string item = path + ".nonzeros[" + std::to_string(k) + "]";
      const json& entry = Array(nonzeros[k], item);
      if (entry.size() != tensor.shape.size() + 1) {
        Fail(item, "expected ", tensor.shape.size(), " indices and a value, found ", entry.size(),
             " numbers");
      }
      std::size_t flat = 0;
      for (std::size_t d = 0; d < tensor.shape.size(); ++d) {
        const long i = Integer(entry[d], item + "[" + std::to_string(d) + "]");
        if (i < 0 || i >= tensor.shape[d]) {
          Fail(item + "[" + std::to_string(d) + "]", "expected an index in 0..",
               tensor.shape[d] - 1, ", found ", i);
        }
        flat = flat * static_cast<std::size_t>(tensor.shape[d]) + static_cast<std::size_t>(i);
      }
      tensor.entries.emplace_back(
          flat, Number(entry.back(), item + "[" + std::to_string(tensor.shape.size()) + "]"));
    }
    return tensor;
  }

 private:
  std::string source_;
};

// Returns "line L, column C" of byte `offset` in `text`.
std::string LineColumn(const std::string& text, std::size_t offset) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// Fills model.A from the file's A arrays: shape [num_obs, num_states...].
void ReadLikelihoods(const Reader& reader, const json& list, core::GenerativeModel& model) {
  const json& a = reader.Array(list, "model.A");
  if (a.empty()) reader.Fail("model.A", "expected at least one modality, found none");
  for (std::size_t m = 0; m < a.size(); ++m) {
    const std::string path = "model.A[" + std::to_string(m) + "]";
    const Reader::Tensor t = reader.ReadTensor(a[m], path);
    std::size_t joint_states = 1;
    for (std::size_t d = 0; d < t.shape.size(); ++d) {
      if (d > 0) joint_states *= static_cast<std::size_t>(t.shape[d]);
      if (static_cast<std::size_t>(t.shape[d]) > kMaxJointStates ||
          joint_states > kMaxJointStates) {
        reader.Fail(path + ".shape", "expected at most ", kMaxJointStates,
                    " observations and joint hidden states");
      }
    }
    std::vector<int> num_states(t.shape.begin() + 1, t.shape.end());
    if (m == 0) {
      model.num_states = num_states;
    } else if (num_states != model.num_states) {
      reader.Fail(path + ".shape", "expected the hidden-state sizes of model.A[0]");
    }
    const auto joint = static_cast<Eigen::Index>(core::NumJointStates(num_states));
    std::vector<Eigen::Triplet<double>> triplets;
    for (const auto& [flat, value] : t.entries) {
      triplets.emplace_back(static_cast<int>(flat / static_cast<std::size_t>(joint)),
                            static_cast<int>(flat % static_cast<std::size_t>(joint)), value);
    }
    core::SparseMatrix matrix(t.shape[0], joint);
    matrix.setFromTriplets(triplets.begin(), triplets.end());
    matrix.makeCompressed();
    model.num_obs.push_back(static_cast<int>(t.shape[0]));
    model.A.push_back(std::move(matrix));
  }
}

// Fills model.B from the file's B arrays: shape [num_states, num_states, num_controls].
void ReadTransitions(const Reader& reader, const json& list, core::GenerativeModel& model) {
  const json& b = reader.Array(list, "model.B");
  if (b.size() != model.num_states.size()) {
    reader.Fail("model.B", "expected ", model.num_states.size(), " factors (as model.A), found ",
                b.size());
  }
  for (std::size_t f = 0; f < b.size(); ++f) {
    const std::string path = "model.B[" + std::to_string(f) + "]";
    const Reader::Tensor t = reader.ReadTensor(b[f], path);
    const long n = model.num_states[f];
    if (t.shape.size() != 3 || t.shape[0] != n || t.shape[1] != n) {
      reader.Fail(path + ".shape", "expected [", n, ", ", n, ", num_controls]");
    }
    const auto controls = static_cast<std::size_t>(t.shape[2]);
    if (controls > kMaxControls) {
      reader.Fail(path + ".shape[2]", "expected at most ", kMaxControls, " controls, found ",
                  controls);
    }
    std::vector<std::vector<Eigen::Triplet<double>>> triplets(controls);
    for (const auto& [flat, value] : t.entries) {
      const std::size_t u = flat % controls;
      const std::size_t rest = flat / controls;
      triplets[u].emplace_back(static_cast<int>(rest / static_cast<std::size_t>(n)),
                               static_cast<int>(rest % static_cast<std::size_t>(n)), value);
    }
    std::vector<core::SparseMatrix> per_control;
    for (std::size_t u = 0; u < controls; ++u) {
      core::SparseMatrix matrix(n, n);
      matrix.setFromTriplets(triplets[u].begin(), triplets[u].end());
      matrix.makeCompressed();
      per_control.push_back(std::move(matrix));
    }
    model.B.push_back(std::move(per_control));
  }
}

// Reads pymdp.legacy's sophisticated-inference keys of the file's "agent" object into
// `options` (docs/model-files.md): sophisticated, si_horizon, si_policy_prune_threshold,
// si_state_prune_threshold, si_prune_penalty, and this project's si_window. sophisticated true
// selects the kSophisticatedPymdp planner, which needs policy_len 1.
void ReadSophisticated(const Reader& reader, const json& agent, core::AgentOptions& options) {
  const auto get = [&](const char* key) -> const json* {
    const auto it = agent.find(key);
    return it == agent.end() ? nullptr : &*it;
  };
  core::SophisticatedOptions& si = options.planner.si;
  if (const json* v = get("si_horizon")) {
    si.horizon = static_cast<int>(reader.Integer(*v, "agent.si_horizon"));
    if (si.horizon < 1) reader.Fail("agent.si_horizon", "expected >= 1, found ", si.horizon);
  }
  const auto probability = [&](const char* key, double& target) {
    if (const json* v = get(key)) {
      target = reader.Number(*v, std::string("agent.") + key);
      if (!(target >= 0.0 && target <= 1.0)) {
        reader.Fail(std::string("agent.") + key, "expected a value in [0, 1], found ", target);
      }
    }
  };
  probability("si_policy_prune_threshold", si.policy_prune_threshold);
  probability("si_state_prune_threshold", si.state_prune_threshold);
  if (const json* v = get("si_prune_penalty")) {
    si.prune_penalty = reader.Number(*v, "agent.si_prune_penalty");
    if (si.prune_penalty < 0.0)
      reader.Fail("agent.si_prune_penalty", "expected >= 0, found ", si.prune_penalty);
  }
  if (const json* v = get("si_window")) {
    si.window = reader.Number(*v, "agent.si_window");
    if (si.window < 1.0) reader.Fail("agent.si_window", "expected >= 1, found ", si.window);
  }
  if (const json* v = get("sophisticated"); v && reader.Boolean(*v, "agent.sophisticated")) {
    if (options.planner.policy_len != 1) {
      reader.Fail("agent.policy_len", "expected 1 with agent.sophisticated (the search plans ",
                  "one action per step to a depth of agent.si_horizon), found ",
                  options.planner.policy_len);
    }
    options.planner.kind = core::PlannerKind::kSophisticatedPymdp;
  }
}

// Fills the agent options from the file's "agent" object.
core::AgentOptions ReadAgent(const Reader& reader, const json& agent,
                             const core::GenerativeModel& model) {
  core::AgentOptions options;
  options.planner.kind = core::PlannerKind::kTree;
  const auto get = [&](const char* key) -> const json* {
    const auto it = agent.find(key);
    return it == agent.end() ? nullptr : &*it;
  };
  if (!agent.is_object()) reader.Fail("agent", "expected an object, found ", agent.type_name());
  if (const json* v = get("policy_len")) {
    options.planner.policy_len = static_cast<int>(reader.Integer(*v, "agent.policy_len"));
    if (options.planner.policy_len < 1)
      reader.Fail("agent.policy_len", "expected >= 1, found ", options.planner.policy_len);
  }
  if (const json* v = get("gamma")) options.planner.gamma = reader.Number(*v, "agent.gamma");
  if (const json* v = get("alpha")) options.alpha = reader.Number(*v, "agent.alpha");
  if (const json* v = get("use_utility"))
    options.planner.use_utility = reader.Boolean(*v, "agent.use_utility");
  if (const json* v = get("use_states_info_gain")) {
    options.planner.use_states_info_gain = reader.Boolean(*v, "agent.use_states_info_gain");
  }
  if (const json* v = get("use_param_info_gain");
      v && reader.Boolean(*v, "agent.use_param_info_gain")) {
    reader.Fail("agent.use_param_info_gain",
                "expected false (parameter learning is not supported)");
  }
  if (const json* v = get("action_selection")) {
    try {
      options.selection = core::ParseSelectionMode(reader.String(*v, "agent.action_selection"));
    } catch (const std::invalid_argument& e) {
      reader.Fail("agent.action_selection", e.what());
    }
  }
  if (const json* v = get("sampling_mode");
      v && reader.String(*v, "agent.sampling_mode") != "marginal") {
    reader.Fail("agent.sampling_mode", "expected \"marginal\", found ", v->dump());
  }
  if (const json* v = get("inference_algo");
      v && reader.String(*v, "agent.inference_algo") != "VANILLA") {
    reader.Fail("agent.inference_algo", "expected \"VANILLA\", found ", v->dump());
  }
  // read for the format's sake only: pymdp 0.0.7.1's Agent constructor replaces its
  // inference_params by the defaults (num_iter 10, dF_tol 0.001), so that is what ran
  if (const json* v = get("num_iter")) reader.Integer(*v, "agent.num_iter");
  if (const json* v = get("dF_tol")) reader.Number(*v, "agent.dF_tol");
  if (const json* v = get("control_fac_idx")) {
    const std::vector<int> factors = reader.Integers(*v, "agent.control_fac_idx");
    for (int f : factors) {
      if (f < 0 || f >= static_cast<int>(model.num_states.size())) {
        reader.Fail("agent.control_fac_idx", "expected factor indices in 0..",
                    model.num_states.size() - 1, ", found ", f);
      }
    }
  }
  ReadSophisticated(reader, agent, options);
  return options;
}

// Reads inductive planning (pymdp.legacy's H, ii_depth, ii_threshold): the optional model.H,
// one goal prior per factor like D, and the agent's ii_depth (10) and ii_threshold (1/16);
// with H, options.planner.si.inductive becomes its backwards induction (core/sophisticated.h).
void ReadInductive(const Reader& reader, const json& model, const json* agent, ModelFile& file) {
  const auto get = [&](const char* key) -> const json* {
    if (agent == nullptr || !agent->is_object()) return nullptr;
    const auto it = agent->find(key);
    return it == agent->end() ? nullptr : &*it;
  };
  int depth = 10;
  double threshold = 1.0 / 16.0;
  if (const json* v = get("ii_depth")) {
    depth = static_cast<int>(reader.Integer(*v, "agent.ii_depth"));
    if (depth < 1) reader.Fail("agent.ii_depth", "expected >= 1, found ", depth);
  }
  if (const json* v = get("ii_threshold")) {
    threshold = reader.Number(*v, "agent.ii_threshold");
    if (!(threshold >= 0.0 && threshold <= 1.0)) {
      reader.Fail("agent.ii_threshold", "expected a value in [0, 1], found ", threshold);
    }
  }
  if (!model.contains("H") || model["H"].is_null()) return;
  const core::Belief H = reader.Vectors(model["H"], "model.H");
  if (H.size() != file.model.num_states.size()) {
    reader.Fail("model.H", "expected ", file.model.num_states.size(),
                " vectors (one per factor), found ", H.size());
  }
  for (std::size_t f = 0; f < H.size(); ++f) {
    if (H[f].size() != file.model.num_states[f]) {
      reader.Fail("model.H[" + std::to_string(f) + "]", "expected ", file.model.num_states[f],
                  " entries, found ", H[f].size());
    }
  }
  file.options.planner.si.inductive = core::BackwardsInduction(file.model, H, threshold, depth);
}

}  // namespace

ModelFile ParseModelFile(const std::string& text, const std::string& source_name) {
  const Reader reader(source_name);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ModelFileError(source_name + ":" + LineColumn(text, e.byte == 0 ? 0 : e.byte - 1) +
                         ": not valid JSON (" + e.what() + ")");
  } catch (const json::exception& e) {
    // e.g. a number too large for a double: nlohmann reports no position
    throw ModelFileError(source_name + ": not valid JSON (" + e.what() + ")");
  }
  if (!root.is_object()) reader.Fail("(top level)", "expected an object, found ", root.type_name());
  const std::string format = reader.String(reader.Field(root, "(top level)", "format"), "format");
  if (format != "ecaif-aif-fixture/1") {
    reader.Fail("format", "expected \"ecaif-aif-fixture/1\", found \"", format, "\"");
  }

  ModelFile file;
  if (root.contains("name")) file.name = reader.String(root["name"], "name");
  if (root.contains("description"))
    file.description = reader.String(root["description"], "description");
  if (root.contains("source")) file.source = reader.String(root["source"], "source");

  // the generative model
  const json& model = reader.Field(root, "(top level)", "model");
  ReadLikelihoods(reader, reader.Field(model, "model", "A"), file.model);
  ReadTransitions(reader, reader.Field(model, "model", "B"), file.model);
  file.model.C = reader.Vectors(reader.Field(model, "model", "C"), "model.C");
  file.model.D = reader.Vectors(reader.Field(model, "model", "D"), "model.D");
  if (model.contains("E") && !model["E"].is_null())
    file.model.E = reader.Vector(model["E"], "model.E");
  try {
    core::ValidateModel(file.model);
  } catch (const std::invalid_argument& e) {
    // ValidateModel names arrays ("B[1][1]: ...") or the model as a whole ("model: ...")
    const std::string what = e.what();
    throw ModelFileError(source_name + ": " + (what.rfind("model: ", 0) == 0 ? "" : "model.") +
                         what);
  }
  // optional "components": the joint state's product layout (core/component_layout.h)
  if (model.contains("components")) {
    const std::vector<int> sizes = reader.Integers(model["components"], "model.components");
    try {
      file.model.layout = core::MakeComponentLayout(file.model, sizes);
    } catch (const std::invalid_argument& e) {
      reader.Fail("model.components", e.what());
    }
  } else {
    // without it, the layout A has, if any (core/layout_detection.h)
    file.model.layout = core::DetectComponentLayout(file.model);
  }

  // agent options and policies
  if (root.contains("agent")) file.options = ReadAgent(reader, root["agent"], file.model);
  ReadInductive(reader, model, root.contains("agent") ? &root["agent"] : nullptr, file);
  if (root.contains("policies")) {
    const json& policies = reader.Array(root["policies"], "policies");
    for (std::size_t p = 0; p < policies.size(); ++p) {
      const std::string path = "policies[" + std::to_string(p) + "]";
      std::vector<std::vector<int>> steps;
      for (std::size_t t = 0; t < reader.Array(policies[p], path).size(); ++t) {
        steps.push_back(reader.Integers(policies[p][t], path + "[" + std::to_string(t) + "]"));
      }
      file.policies.push_back(std::move(steps));
    }
  }

  // the steps
  const json& steps = reader.Array(reader.Field(root, "(top level)", "steps"), "steps");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const std::string path = "steps[" + std::to_string(k) + "]";
    const json& step = steps[k];
    ModelFileStep s;
    const json& obs = reader.Array(reader.Field(step, path, "obs"), path + ".obs");
    for (std::size_t m = 0; m < obs.size(); ++m) {
      const std::string item = path + ".obs[" + std::to_string(m) + "]";
      s.obs.push_back(obs[m].is_null() ? core::kMissingObservation
                                       : static_cast<int>(reader.Integer(obs[m], item)));
    }
    try {
      core::ValidateObservation(file.model, s.obs);
    } catch (const std::invalid_argument& e) {
      reader.Fail(path + ".obs", e.what());
    }
    if (step.contains("qs")) s.qs = reader.Vectors(step["qs"], path + ".qs");
    if (step.contains("G")) s.G = reader.Vector(step["G"], path + ".G");
    if (step.contains("q_pi")) s.q_pi = reader.Vector(step["q_pi"], path + ".q_pi");
    if (step.contains("action_marginals")) {
      s.action_marginals = reader.Vectors(step["action_marginals"], path + ".action_marginals");
    }
    if (step.contains("action_probabilities")) {
      s.action_probabilities =
          reader.Vectors(step["action_probabilities"], path + ".action_probabilities");
    }
    if (step.contains("action")) s.action = reader.Integers(step["action"], path + ".action");
    if (step.contains("action_name"))
      s.action_name = reader.String(step["action_name"], path + ".action_name");
    file.steps.push_back(std::move(s));
  }
  return file;
}

ModelFile LoadModelFile(const std::filesystem::path& path) {
  const std::optional<std::string> text = common::ReadWholeFile(path);
  if (!text) throw ModelFileError(path.string() + ": cannot be read (missing or not permitted)");
  return ParseModelFile(*text, path.string());
}

}  // namespace ecaif::io
