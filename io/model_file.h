#pragma once

// Reader of ecaif's model files: the `ecaif-aif-fixture/1` JSON format of docs/model-files.md
// (a generative model, pymdp agent options and a sequence of observations, optionally with the
// results pymdp computed for each step).

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/agent.h"
#include "core/generative_model.h"

namespace ecaif::io {

// A malformed model file. what() reads "FILE: PLACE: what was expected, what was found", with
// PLACE a JSON path such as model.B[0].data[17] or line:column for syntax errors.
class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One step of a model file: the observation given to infer_states and, when the file holds
// them (fixtures do), the reference results of that step.
struct ModelFileStep {
  core::Observation obs;
  std::optional<core::Belief> qs;
  std::optional<Eigen::VectorXd> G;
  std::optional<Eigen::VectorXd> q_pi;
  std::optional<std::vector<Eigen::VectorXd>> action_marginals;
  std::optional<std::vector<Eigen::VectorXd>> action_probabilities;
  std::optional<core::Action> action;
  std::string action_name;
  // Learning files (docs/model-files.md): true when a trial starts at this step (the new-trial
  // calls run before its state inference); the concentrations and arrays after this step's
  // updates (pA, A: per modality, A's layout; pB, B: per factor and control, B's layout), and on
  // a new-trial step pD and D after its UpdateD.
  bool new_trial = false;
  std::optional<std::vector<core::SparseMatrix>> pA;
  std::optional<std::vector<core::SparseMatrix>> A;
  std::optional<std::vector<std::vector<core::SparseMatrix>>> pB;
  std::optional<std::vector<std::vector<core::SparseMatrix>>> B;
  std::optional<std::vector<Eigen::VectorXd>> pD;
  std::optional<std::vector<Eigen::VectorXd>> D;
};

// The whole file.
struct ModelFile {
  std::string name;
  std::string description;
  std::string source;
  core::GenerativeModel model;
  core::AgentOptions options;
  // The file's policies, [policy][t][factor], when it lists them (checked against
  // ConstructPolicies by the tests; not needed to run).
  std::vector<std::vector<std::vector<int>>> policies;
  // True when the file states its learning_loop (which must be the loop of
  // core/learning_agent.h).
  bool learning_loop = false;
  std::vector<ModelFileStep> steps;
};

// Parses `text` (the content of a file named `source_name`, used in messages). Arrays may be
// dense {"shape", "data"} (row-major) or sparse {"shape", "nonzeros": [[i0, .., value], ...]}.
// An optional model.components, a list of component sizes, sets the model's component layout
// (core::MakeComponentLayout); a layout A does not have is a ModelFileError. Without it, the
// layout is the one core::DetectComponentLayout finds in A (none when A has no such structure).
// Optional concentrations model.pA, pB, pD are stored on A's and B's patterns
// (core::MakeOnPattern). Validates the model (core::ValidateModel) and every observation. Every
// object's keys are checked against the format's list: an unknown key is a ModelFileError naming
// its JSON path and the nearest known key ("agent.polcy_len: unknown key (did you mean
// policy_len?)"). Throws ModelFileError.
ModelFile ParseModelFile(const std::string& text, const std::string& source_name);

// Reads and parses the file at `path`. Throws ModelFileError (also when it cannot be read).
ModelFile LoadModelFile(const std::filesystem::path& path);

}  // namespace ecaif::io
