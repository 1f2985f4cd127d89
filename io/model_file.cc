#include "io/model_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/file.h"
#include "core/component_layout.h"
#include "core/layout_detection.h"
#include "core/learning.h"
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

// The keys each object of the format may hold (docs/model-files.md), the one list the reader
// checks every object against: a key not listed for its object is refused (CheckKeys), never
// skipped.
const std::map<std::string, std::vector<std::string>>& KnownKeys() {
  static const std::map<std::string, std::vector<std::string>> known = {
      {"top level",
       {"format", "name", "description", "source", "model", "agent", "policies", "steps",
        "learning_loop"}},
      {"model", {"A", "B", "C", "D", "E", "H", "components", "pA", "pB", "pD"}},
      {"array", {"shape", "data", "nonzeros"}},
      {"agent",
       {"policy_len",
        "gamma",
        "alpha",
        "use_utility",
        "use_states_info_gain",
        "use_param_info_gain",
        "action_selection",
        "sampling_mode",
        "inference_algo",
        "num_iter",
        "dF_tol",
        "control_fac_idx",
        "lr_pA",
        "lr_pB",
        "lr_pD",
        "modalities_to_learn",
        "factors_to_learn",
        "sophisticated",
        "si_horizon",
        "si_policy_prune_threshold",
        "si_state_prune_threshold",
        "si_prune_penalty",
        "si_window",
        "ii_depth",
        "ii_threshold"}},
      {"learning_loop", {"step", "new_trial"}},
      {"step",
       {"obs", "qs", "G", "q_pi", "action_marginals", "action_probabilities", "action",
        "action_name", "new_trial", "pA", "pB", "A", "B", "pD", "D"}},
  };
  return known;
}

// The calls of pymdp's learning loop that ecaif runs (core/learning_agent.h), as a file's
// learning_loop states them: a file stating any other loop is refused.
const std::vector<std::string> kLoopStep = {
    "infer_states(obs)", "update_A(obs) if model.pA",
    "update_B(qs_prev) if model.pB, from the second step of a trial on", "infer_policies()",
    "sample_action()"};
const std::vector<std::string> kLoopNewTrial = {"update_D(qs_first) if model.pD", "reset()"};

// Returns the edit distance (insertions, deletions, substitutions) between `a` and `b`.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// Returns `text` in lower case (ASCII).
std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Returns the known key nearest to `key`: the least edit distance ignoring case, then the least
// with case, then the first listed.
std::string NearestKey(const std::string& key, const std::vector<std::string>& known) {
  const auto distance = [&](const std::string& candidate) {
    return std::make_pair(EditDistance(Lower(key), Lower(candidate)), EditDistance(key, candidate));
  };
  std::string best = known.front();
  auto best_distance = distance(best);
  for (const std::string& candidate : known) {
    const auto d = distance(candidate);
    if (d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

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

  // Refuses every key of `object` (found at `path`, "" for the top level) that KnownKeys does
  // not list for objects of `kind`, naming its path and the nearest known key.
  void CheckKeys(const json& object, const std::string& path, const std::string& kind) const {
    if (!object.is_object()) return;
    const std::vector<std::string>& known = KnownKeys().at(kind);
    for (const auto& item : object.items()) {
      if (std::find(known.begin(), known.end(), item.key()) != known.end()) continue;
      Fail(path.empty() ? item.key() : path + "." + item.key(), "unknown key (did you mean ",
           NearestKey(item.key(), known), "?)");
    }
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
    CheckKeys(value, path, "array");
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

// Returns the array `t` of shape [rows, d1, d2, ...] as a rows x (d1 * d2 * ...) matrix, the
// trailing dimensions flattened in C order (A's layout).
core::SparseMatrix LikelihoodMatrix(const Reader::Tensor& t) {
  const std::size_t joint = t.size() / static_cast<std::size_t>(t.shape[0]);
  std::vector<Eigen::Triplet<double>> triplets;
  for (const auto& [flat, value] : t.entries) {
    triplets.emplace_back(static_cast<int>(flat / joint), static_cast<int>(flat % joint), value);
  }
  core::SparseMatrix matrix(t.shape[0], static_cast<Eigen::Index>(joint));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  matrix.makeCompressed();
  return matrix;
}

// Returns the array `t` of shape [n, n, controls] as one n x n matrix per control (B's layout).
std::vector<core::SparseMatrix> TransitionMatrices(const Reader::Tensor& t) {
  const auto n = static_cast<std::size_t>(t.shape[0]);
  const auto controls = static_cast<std::size_t>(t.shape[2]);
  std::vector<std::vector<Eigen::Triplet<double>>> triplets(controls);
  for (const auto& [flat, value] : t.entries) {
    const std::size_t u = flat % controls;
    const std::size_t rest = flat / controls;
    triplets[u].emplace_back(static_cast<int>(rest / n), static_cast<int>(rest % n), value);
  }
  std::vector<core::SparseMatrix> per_control;
  for (std::size_t u = 0; u < controls; ++u) {
    core::SparseMatrix matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    matrix.setFromTriplets(triplets[u].begin(), triplets[u].end());
    matrix.makeCompressed();
    per_control.push_back(std::move(matrix));
  }
  return per_control;
}

// Returns the shape of the model's A[m] (`likelihood`) or B[m] as a file states it.
std::vector<long> ShapeOf(const core::GenerativeModel& model, std::size_t index, bool likelihood) {
  if (likelihood) {
    std::vector<long> shape = {model.num_obs[index]};
    for (int n : model.num_states) shape.push_back(n);
    return shape;
  }
  const long n = model.num_states[index];
  return {n, n, static_cast<long>(model.B[index].size())};
}

// Returns `shape` as JSON text, e.g. [3,3,2].
std::string ShapeText(const std::vector<long>& shape) { return json(shape).dump(); }

// Reads a list of arrays shaped like the model's A (`likelihood`) or B, one per modality
// (factor), found at `path`: concentrations and the per-step arrays of a learning file.
std::vector<Reader::Tensor> ReadArraysLike(const Reader& reader, const json& list,
                                           const std::string& path,
                                           const core::GenerativeModel& model, bool likelihood) {
  const json& arrays = reader.Array(list, path);
  const std::size_t count = likelihood ? model.A.size() : model.B.size();
  if (arrays.size() != count) {
    reader.Fail(path, "expected ", count, likelihood ? " modalities" : " factors", " (as model.",
                likelihood ? "A" : "B", "), found ", arrays.size());
  }
  std::vector<Reader::Tensor> tensors;
  for (std::size_t i = 0; i < count; ++i) {
    const std::string item = path + "[" + std::to_string(i) + "]";
    Reader::Tensor t = reader.ReadTensor(arrays[i], item);
    const std::vector<long> expected = ShapeOf(model, i, likelihood);
    if (t.shape != expected) {
      reader.Fail(item + ".shape", "expected ", ShapeText(expected), " (as model.",
                  likelihood ? "A" : "B", "[", i, "]), found ", ShapeText(t.shape));
    }
    tensors.push_back(std::move(t));
  }
  return tensors;
}

// Reads a list of A-shaped arrays at `path` as matrices (A's layout).
std::vector<core::SparseMatrix> ReadLikelihoodsLike(const Reader& reader, const json& list,
                                                    const std::string& path,
                                                    const core::GenerativeModel& model) {
  std::vector<core::SparseMatrix> matrices;
  for (const Reader::Tensor& t : ReadArraysLike(reader, list, path, model, true)) {
    matrices.push_back(LikelihoodMatrix(t));
  }
  return matrices;
}

// Reads a list of B-shaped arrays at `path` as matrices per factor and control (B's layout).
std::vector<std::vector<core::SparseMatrix>> ReadTransitionsLike(
    const Reader& reader, const json& list, const std::string& path,
    const core::GenerativeModel& model) {
  std::vector<std::vector<core::SparseMatrix>> matrices;
  for (const Reader::Tensor& t : ReadArraysLike(reader, list, path, model, false)) {
    matrices.push_back(TransitionMatrices(t));
  }
  return matrices;
}

// Returns `values` on the stored pattern of `pattern` (core::MakeOnPattern), failing at `path`.
core::SparseMatrix OnPattern(const Reader& reader, const core::SparseMatrix& pattern,
                             const core::SparseMatrix& values, const std::string& path,
                             const std::string& array) {
  try {
    return core::MakeOnPattern(pattern, values);
  } catch (const std::invalid_argument& e) {
    reader.Fail(path, e.what(), " (", array, " is 0 there: concentrations are stored where ", array,
                " is nonzero)");
  }
}

// Fills model.pA, pB and pD from the optional keys of the file's model, each array on the
// stored pattern of its A[m] or B[f][u] (GenerativeModel::pA).
void ReadConcentrations(const Reader& reader, const json& model_json,
                        core::GenerativeModel& model) {
  if (model_json.contains("pA")) {
    const std::vector<core::SparseMatrix> pA =
        ReadLikelihoodsLike(reader, model_json["pA"], "model.pA", model);
    for (std::size_t m = 0; m < pA.size(); ++m) {
      const std::string index = "[" + std::to_string(m) + "]";
      model.pA.push_back(OnPattern(reader, model.A[m], pA[m], "model.pA" + index, "A" + index));
    }
  }
  if (model_json.contains("pB")) {
    const std::vector<std::vector<core::SparseMatrix>> pB =
        ReadTransitionsLike(reader, model_json["pB"], "model.pB", model);
    for (std::size_t f = 0; f < pB.size(); ++f) {
      std::vector<core::SparseMatrix> per_control;
      for (std::size_t u = 0; u < pB[f].size(); ++u) {
        const std::string index = "[" + std::to_string(f) + "]";
        per_control.push_back(OnPattern(reader, model.B[f][u], pB[f][u], "model.pB" + index,
                                        "B" + index + "[:, :, " + std::to_string(u) + "]"));
      }
      model.pB.push_back(std::move(per_control));
    }
  }
  if (model_json.contains("pD")) model.pD = reader.Vectors(model_json["pD"], "model.pD");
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
    model.num_obs.push_back(static_cast<int>(t.shape[0]));
    model.A.push_back(LikelihoodMatrix(t));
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
    model.B.push_back(TransitionMatrices(t));
  }
}

// Returns a modalities_to_learn / factors_to_learn value: "all" (nullopt) or a list of indices
// in 0 .. count - 1.
std::optional<std::vector<int>> ReadSelection(const Reader& reader, const json& value,
                                              const std::string& path, std::size_t count,
                                              const char* what) {
  if (value.is_string()) {
    if (value.get<std::string>() != "all") {
      reader.Fail(path, "expected \"all\" or a list of ", what, " indices, found ", value.dump());
    }
    return std::nullopt;
  }
  const std::vector<int> indices = reader.Integers(value, path);
  for (int i : indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= count) {
      reader.Fail(path, "expected ", what, " indices in 0..", count - 1, ", found ", i);
    }
  }
  return indices;
}

// Checks the file's learning_loop: the keys "step" and "new_trial", each exactly the calls
// ecaif runs (kLoopStep, kLoopNewTrial).
void CheckLearningLoop(const Reader& reader, const json& loop) {
  if (!loop.is_object()) {
    reader.Fail("learning_loop", "expected an object, found ", loop.type_name());
  }
  reader.CheckKeys(loop, "learning_loop", "learning_loop");
  for (const auto& [key, calls] :
       {std::pair<const char*, const std::vector<std::string>*>{"step", &kLoopStep},
        {"new_trial", &kLoopNewTrial}}) {
    const std::string path = std::string("learning_loop.") + key;
    const json& list = reader.Array(reader.Field(loop, "learning_loop", key), path);
    std::vector<std::string> found;
    for (std::size_t i = 0; i < list.size(); ++i) {
      found.push_back(reader.String(list[i], path + "[" + std::to_string(i) + "]"));
    }
    if (found != *calls) {
      reader.Fail(path, "expected ", json(*calls).dump(), " (the loop ecaif runs), found ",
                  list.dump());
    }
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
  reader.CheckKeys(agent, "agent", "agent");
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
  if (const json* v = get("use_param_info_gain")) {
    options.planner.use_param_info_gain = reader.Boolean(*v, "agent.use_param_info_gain");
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
  // learning (core/learning.h)
  for (const auto& [key, rate] : {std::pair<const char*, double*>{"lr_pA", &options.learning.lr_pA},
                                  {"lr_pB", &options.learning.lr_pB},
                                  {"lr_pD", &options.learning.lr_pD}}) {
    if (const json* v = get(key)) {
      *rate = reader.Number(*v, std::string("agent.") + key);
      if (*rate < 0.0)
        reader.Fail(std::string("agent.") + key, "expected a rate >= 0, found ", *rate);
    }
  }
  if (const json* v = get("modalities_to_learn")) {
    options.learning.modalities_to_learn =
        ReadSelection(reader, *v, "agent.modalities_to_learn", model.num_obs.size(), "modality");
  }
  if (const json* v = get("factors_to_learn")) {
    options.learning.factors_to_learn =
        ReadSelection(reader, *v, "agent.factors_to_learn", model.num_states.size(), "factor");
  }
  try {
    core::ValidateLearningOptions(model, options.learning);
  } catch (const std::invalid_argument& e) {
    reader.Fail("agent", e.what());
  }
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

// Reads the learning keys of one step at `path` (new_trial, pA, pB, A, B, pD, D) into `s`.
void ReadLearningStep(const Reader& reader, const json& step, const std::string& path,
                      const core::GenerativeModel& model, ModelFileStep& s) {
  if (step.contains("new_trial")) {
    s.new_trial = reader.Boolean(step["new_trial"], path + ".new_trial");
  }
  if (step.contains("pA")) s.pA = ReadLikelihoodsLike(reader, step["pA"], path + ".pA", model);
  if (step.contains("A")) s.A = ReadLikelihoodsLike(reader, step["A"], path + ".A", model);
  if (step.contains("pB")) s.pB = ReadTransitionsLike(reader, step["pB"], path + ".pB", model);
  if (step.contains("B")) s.B = ReadTransitionsLike(reader, step["B"], path + ".B", model);
  for (const auto& [key, target] :
       {std::pair<const char*, std::optional<std::vector<Eigen::VectorXd>>*>{"pD", &s.pD},
        {"D", &s.D}}) {
    if (!step.contains(key)) continue;
    const std::string item = path + "." + key;
    *target = reader.Vectors(step[key], item);
    if ((*target)->size() != model.num_states.size()) {
      reader.Fail(item, "expected ", model.num_states.size(), " factors, found ",
                  (*target)->size());
    }
    for (std::size_t f = 0; f < (*target)->size(); ++f) {
      if ((**target)[f].size() != model.num_states[f]) {
        reader.Fail(item + "[" + std::to_string(f) + "]", "expected ", model.num_states[f],
                    " entries, found ", (**target)[f].size());
      }
    }
  }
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
  reader.CheckKeys(root, "", "top level");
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
  reader.CheckKeys(model, "model", "model");
  ReadLikelihoods(reader, reader.Field(model, "model", "A"), file.model);
  ReadTransitions(reader, reader.Field(model, "model", "B"), file.model);
  file.model.C = reader.Vectors(reader.Field(model, "model", "C"), "model.C");
  file.model.D = reader.Vectors(reader.Field(model, "model", "D"), "model.D");
  if (model.contains("E") && !model["E"].is_null())
    file.model.E = reader.Vector(model["E"], "model.E");
  ReadConcentrations(reader, model, file.model);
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

  if (root.contains("learning_loop")) {
    CheckLearningLoop(reader, root["learning_loop"]);
    file.learning_loop = true;
  }

  // the steps
  const json& steps = reader.Array(reader.Field(root, "(top level)", "steps"), "steps");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const std::string path = "steps[" + std::to_string(k) + "]";
    const json& step = steps[k];
    reader.CheckKeys(step, path, "step");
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
    ReadLearningStep(reader, step, path, file.model, s);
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
