// ecaif._ecaif: the thin pybind11 binding of the core (and the model-file reader) under the
// Python package (python/ecaif/). It converts numpy arrays to the core's types and back and
// calls the core's free functions; the pymdp-shaped Agent and its state live in Python
// (python/ecaif/agent.py). Bad input throws std::invalid_argument in the core, which pybind11
// raises as ValueError; io::ModelFileError is raised as ValueError too.
//
// The numpy conversions and the Model live in python/model_arrays.h; this file holds the
// options and results as Python sees them and the bindings, one function per group.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/agent.h"
#include "core/component_layout.h"
#include "core/layout_detection.h"
#include "core/learning.h"
#include "core/planner.h"
#include "core/sophisticated.h"
#include "io/model_file.h"
#include "python/model_arrays.h"

namespace py = pybind11;

namespace ecaif::python {
namespace {

// Returns the agent options of a model file as a dict of pymdp Agent arguments (pymdp.legacy's
// for sophisticated inference, and this project's planner "si" with si_window; the inductive
// I, when the file has H, under the key "I").
py::dict AgentArguments(const core::AgentOptions& options) {
  py::dict out;
  out["policy_len"] = options.planner.policy_len;
  out["gamma"] = options.planner.gamma;
  out["alpha"] = options.alpha;
  out["use_utility"] = options.planner.use_utility;
  out["use_states_info_gain"] = options.planner.use_states_info_gain;
  out["use_param_info_gain"] = options.planner.use_param_info_gain;
  out["action_selection"] = std::string(core::SelectionModeName(options.selection));
  const core::LearningOptions& learning = options.learning;
  out["lr_pA"] = learning.lr_pA;
  out["lr_pB"] = learning.lr_pB;
  out["lr_pD"] = learning.lr_pD;
  const auto selection = [](const std::optional<std::vector<int>>& s) -> py::object {
    if (!s) return py::str("all");
    return py::cast(*s);
  };
  out["modalities_to_learn"] = selection(learning.modalities_to_learn);
  out["factors_to_learn"] = selection(learning.factors_to_learn);
  const core::SophisticatedOptions& si = options.planner.si;
  out["sophisticated"] = options.planner.kind == core::PlannerKind::kSophisticatedPymdp;
  if (options.planner.kind == core::PlannerKind::kSophisticated) out["planner"] = "si";
  out["si_horizon"] = si.horizon;
  out["si_policy_prune_threshold"] = si.policy_prune_threshold;
  out["si_state_prune_threshold"] = si.state_prune_threshold;
  out["si_prune_penalty"] = si.prune_penalty;
  out["si_window"] = si.window;
  if (!si.inductive.empty()) {
    py::list I;
    for (const Eigen::MatrixXd& m : si.inductive) {
      py::array_t<double> a(
          {static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        for (Eigen::Index j = 0; j < m.cols(); ++j) a.mutable_data()[i * m.cols() + j] = m(i, j);
      }
      I.append(std::move(a));
    }
    out["I"] = I;
  }
  return out;
}

// Returns one step of a model file as a dict: obs, and the reference results it holds.
py::dict StepDict(const io::ModelFileStep& step) {
  py::dict out;
  py::list obs;
  for (int o : step.obs) {
    if (o == core::kMissingObservation) {
      obs.append(py::none());
    } else {
      obs.append(o);
    }
  }
  out["obs"] = obs;
  if (step.qs) out["qs"] = ToArrays(*step.qs);
  if (step.G) out["G"] = ToArray(*step.G);
  if (step.q_pi) out["q_pi"] = ToArray(*step.q_pi);
  if (step.action_marginals) out["action_marginals"] = ToArrays(*step.action_marginals);
  if (step.action_probabilities) {
    out["action_probabilities"] = ToArrays(*step.action_probabilities);
  }
  if (step.action) out["action"] = *step.action;
  if (step.new_trial) out["new_trial"] = true;
  return out;
}

}  // namespace
}  // namespace ecaif::python

namespace {

namespace ep = ecaif::python;
namespace core = ecaif::core;

// The Python class of ep::Model.
using ModelClass = py::class_<ep::Model, std::shared_ptr<ep::Model>>;

// Binds Model's constructor and its arrays and sizes (read-only properties).
void BindModelArrays(ModelClass& model) {
  model
      .def(py::init(&ep::MakeModel), py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"),
           py::arg("E") = py::none(), py::arg("components") = py::none(),
           py::arg("detect_layout") = true, py::arg("pA") = py::none(), py::arg("pB") = py::none(),
           py::arg("pD") = py::none(),
           "A[m]: [num_obs, num_states...]; B[f]: [n, n, num_controls]; C[m], D[f]: 1-D; E: 1-D "
           "or None (uniform); pA, pB, pD: None or shaped like A, B, D, positive exactly where "
           "they are, with A = norm(pA) (B, D likewise). Raises ValueError on a malformed model "
           "or a layout A does not have.")
      .def_property_readonly("num_states",
                             [](const ep::Model& self) { return self.model.num_states; })
      .def_property_readonly("num_obs", [](const ep::Model& self) { return self.model.num_obs; })
      .def_property_readonly("num_controls",
                             [](const ep::Model& self) { return core::NumControls(self.model); })
      .def_property_readonly(
          "D", [](const ep::Model& self) { return ep::ToArrays(self.model.D); },
          "The prior over initial states, one array per factor (copies).")
      .def_property_readonly(
          "C", [](const ep::Model& self) { return ep::ToArrays(self.model.C); },
          "The log-preferences, one array per modality (copies).")
      .def(
          "with_preferences",
          [](const ep::Model& self, const std::vector<ep::DenseArray>& C) {
            auto out = std::make_shared<ep::Model>(self);
            out->model.C = ep::ToVectors(C, "C");
            core::ValidateModel(out->model);
            return out;
          },
          py::arg("C"),
          "A copy of the model with the log-preferences C (one vector per modality); A, B and "
          "the layout are shared or copied as they are. Raises ValueError on a malformed C.")
      .def_property_readonly(
          "A",
          [](const ep::Model& self) {
            py::list out;
            for (const core::SparseMatrix& a : self.model.A) {
              out.append(ep::DenseLikelihood(a, self.model.num_states));
            }
            return out;
          },
          "A as dense arrays, [num_obs, num_states...] per modality (copies).")
      .def_property_readonly(
          "B",
          [](const ep::Model& self) {
            py::list out;
            for (const auto& b : self.model.B) out.append(ep::DenseTransitions(b));
            return out;
          },
          "B as dense arrays, [n, n, num_controls] per factor (copies).")
      .def_property_readonly(
          "pA",
          [](const ep::Model& self) -> py::object {
            if (self.model.pA.empty()) return py::none();
            py::list out;
            for (const core::SparseMatrix& p : self.model.pA) {
              out.append(ep::DenseLikelihood(p, self.model.num_states));
            }
            return out;
          },
          "The concentrations of A, shaped like A (copies), or None.")
      .def_property_readonly(
          "pB",
          [](const ep::Model& self) -> py::object {
            if (self.model.pB.empty()) return py::none();
            py::list out;
            for (const auto& p : self.model.pB) out.append(ep::DenseTransitions(p));
            return out;
          },
          "The concentrations of B, shaped like B (copies), or None.");
}

// Binds Model's learning methods (learn_A, learn_B, learn_D) and its remaining properties.
void BindModelLearning(ModelClass& model) {
  model
      .def_property_readonly(
          "pD",
          [](const ep::Model& self) -> py::object {
            if (self.model.pD.empty()) return py::none();
            return ep::ToArrays(self.model.pD);
          },
          "The concentrations of D, one array per factor (copies), or None.")
      .def_property_readonly("has_pA", [](const ep::Model& self) { return !self.model.pA.empty(); })
      .def_property_readonly("has_pB", [](const ep::Model& self) { return !self.model.pB.empty(); })
      .def(
          "learn_A",
          [](ep::Model& self, const std::vector<std::optional<long>>& obs,
             const std::vector<ep::DenseArray>& qs, double lr_pA,
             const std::optional<std::vector<int>>& modalities_to_learn) {
            const core::Observation o = ep::ToObservation(obs);
            core::ValidateObservation(self.model, o);
            const core::Belief q = ep::CheckedBelief(self.model, qs, "qs");
            const core::LearningOptions options = ep::LearningOptionsOf(
                self.model, lr_pA, 1.0, 1.0, modalities_to_learn, std::nullopt);
            core::UpdateA(self.model, o, q, options);
          },
          py::arg("obs"), py::arg("qs"), py::arg("lr_pA"), py::arg("modalities_to_learn"),
          "pymdp's update_A in place (core::UpdateA): pA[m] += lr_pA onehot(obs[m]) x qs where "
          "A[m] > 0 for the modalities to learn (None: all), A = norm(pA). No effect without "
          "pA. Raises ValueError on a bad observation, belief, rate or index.")
      .def(
          "learn_B",
          [](ep::Model& self, const std::vector<ep::DenseArray>& qs,
             const std::vector<ep::DenseArray>& qs_prev, const std::vector<int>& action,
             double lr_pB, const std::optional<std::vector<int>>& factors_to_learn) {
            const core::Belief q = ep::CheckedBelief(self.model, qs, "qs");
            const core::Belief prev = ep::CheckedBelief(self.model, qs_prev, "qs_prev");
            const std::vector<int> controls = core::NumControls(self.model);
            if (action.size() != controls.size()) {
              throw std::invalid_argument("action: expected one control per factor");
            }
            for (std::size_t f = 0; f < action.size(); ++f) {
              if (action[f] < 0 || action[f] >= controls[f]) {
                throw std::invalid_argument("action[" + std::to_string(f) + "]: expected 0.." +
                                            std::to_string(controls[f] - 1));
              }
            }
            const core::LearningOptions options =
                ep::LearningOptionsOf(self.model, 1.0, lr_pB, 1.0, std::nullopt, factors_to_learn);
            core::UpdateB(self.model, q, prev, action, options);
          },
          py::arg("qs"), py::arg("qs_prev"), py::arg("action"), py::arg("lr_pB"),
          py::arg("factors_to_learn"),
          "pymdp's update_B in place (core::UpdateB): pB[f][:, :, action[f]] += lr_pB qs[f] x "
          "qs_prev[f] where B > 0 for the factors to learn (None: all), B = norm(pB). No effect "
          "without pB. Raises ValueError on a bad belief, action, rate or index.")
      .def(
          "learn_D",
          [](ep::Model& self, const std::vector<ep::DenseArray>& qs_first, double lr_pD,
             const std::optional<std::vector<int>>& factors_to_learn) {
            const core::Belief q = ep::CheckedBelief(self.model, qs_first, "qs_t0");
            const core::LearningOptions options =
                ep::LearningOptionsOf(self.model, 1.0, 1.0, lr_pD, std::nullopt, factors_to_learn);
            core::UpdateD(self.model, q, options);
          },
          py::arg("qs_first"), py::arg("lr_pD"), py::arg("factors_to_learn"),
          "pymdp's update_D in place (core::UpdateD): pD[f] += lr_pD qs_first[f] where pD > 0 "
          "for the factors to learn (None: all), D = norm(pD) for every factor. No effect "
          "without pD. Raises ValueError on a bad belief, rate or index.")
      .def_property_readonly(
          "components",
          [](const ep::Model& self) -> std::optional<std::vector<int>> {
            if (!self.model.layout) return std::nullopt;
            return self.model.layout->sizes;
          },
          "The component sizes of the model's layout (first slowest), or None.");
}

// Binds state inference and policy inference: infer_states, predict_states.
void BindInference(py::module_& m) {
  m.def(
      "infer_states",
      [](const ep::Model& self, const std::vector<std::optional<long>>& obs,
         const std::vector<ep::DenseArray>& prior, int num_iter, double dF_tol) {
        const core::Observation o = ep::ToObservation(obs);
        core::ValidateObservation(self.model, o);
        const core::Belief p = ep::ToVectors(prior, "prior");
        if (p.size() != self.model.num_states.size()) {
          throw std::invalid_argument("prior: expected one vector per factor");
        }
        for (std::size_t f = 0; f < p.size(); ++f) {
          if (p[f].size() != self.model.num_states[f]) {
            throw std::invalid_argument("prior[" + std::to_string(f) + "]: expected " +
                                        std::to_string(self.model.num_states[f]) + " entries");
          }
        }
        core::InferenceOptions options;
        options.num_iter = num_iter;
        options.dF_tol = dF_tol;
        return ep::ToArrays(core::InferStates(self.model, o, p, options));
      },
      py::arg("model"), py::arg("obs"), py::arg("prior"), py::arg("num_iter") = 10,
      py::arg("dF_tol") = 0.001,
      "The posterior over states (one array per factor) of `obs` (an int per modality, None "
      "when missing) under `prior` (one array per factor): pymdp's VANILLA inference.");

  m.def(
      "predict_states",
      [](const ep::Model& self, const std::vector<ep::DenseArray>& qs,
         const std::vector<int>& action) {
        const core::Belief q = ep::ToVectors(qs, "qs");
        const std::vector<int> controls = core::NumControls(self.model);
        if (q.size() != controls.size() || action.size() != controls.size()) {
          throw std::invalid_argument("qs and action: expected one entry per factor");
        }
        for (std::size_t f = 0; f < q.size(); ++f) {
          if (q[f].size() != self.model.num_states[f]) {
            throw std::invalid_argument("qs[" + std::to_string(f) + "]: expected " +
                                        std::to_string(self.model.num_states[f]) + " entries");
          }
          if (action[f] < 0 || action[f] >= controls[f]) {
            throw std::invalid_argument("action[" + std::to_string(f) + "]: expected 0.." +
                                        std::to_string(controls[f] - 1));
          }
        }
        return ep::ToArrays(core::PredictStates(self.model, q, action));
      },
      py::arg("model"), py::arg("qs"), py::arg("action"),
      "qs'[f] = B[f][:, :, action[f]] qs[f]: the belief one step ahead.");
}

// Binds auto_prune_mass.
void BindPlannerDefaults(py::module_& m) {
  m.def(
      "auto_prune_mass",
      [](const std::string& planner) {
        return core::AutoPruneMass(core::ParsePlannerKind(planner));
      },
      py::arg("planner"),
      "The cut a planner takes when none is given (core::AutoPruneMass): 0.001 for 'si', 0 for "
      "'tree', 'enumerate' and 'si_pymdp'.");
}

// Binds infer_policies, backwards_induction.
void BindPlanning(py::module_& m) {
  m.def(
      "infer_policies",
      [](const ep::Model& self, const std::vector<ep::DenseArray>& qs, int policy_len, double gamma,
         bool use_utility, bool use_states_info_gain, const std::string& planner,
         std::size_t max_policies, bool use_param_info_gain, int si_horizon,
         double si_policy_prune_threshold, double si_state_prune_threshold, double si_prune_penalty,
         double si_window, bool si_reference, const std::vector<ep::DenseArray>& inductive,
         double prune_mass) {
        const core::Belief q = ep::ToVectors(qs, "qs");
        if (q.size() != self.model.num_states.size()) {
          throw std::invalid_argument("qs: expected one vector per factor");
        }
        for (std::size_t f = 0; f < q.size(); ++f) {
          if (q[f].size() != self.model.num_states[f]) {
            throw std::invalid_argument("qs[" + std::to_string(f) + "]: expected " +
                                        std::to_string(self.model.num_states[f]) + " entries");
          }
        }
        const core::SophisticatedOptions si = ep::SophisticatedOptionsOf(
            si_horizon, si_policy_prune_threshold, si_state_prune_threshold, si_prune_penalty,
            si_window, si_reference, inductive);
        core::PlannerOptions options =
            ep::PlannerOptionsOf(policy_len, gamma, use_utility, use_states_info_gain,
                                 use_param_info_gain, planner, max_policies, si);
        options.prune_mass = prune_mass;
        core::PolicyPosterior posterior = core::InferPolicies(self.model, q, options);
        py::dict out;
        out["num_policies"] = posterior.num_policies;
        out["materialized"] = posterior.G.size() > 0;
        // G and q_pi (160,000 entries at the paper's policy_len 4) are handed over, not copied
        out["G"] = ep::MoveToArray(std::move(posterior.G));
        out["q_pi"] = ep::MoveToArray(std::move(posterior.q_pi));
        out["action_marginals"] = ep::ToArrays(posterior.action_marginals);
        return out;
      },
      py::arg("model"), py::arg("qs"), py::arg("policy_len"), py::arg("gamma"),
      py::arg("use_utility"), py::arg("use_states_info_gain"), py::arg("planner") = "tree",
      py::arg("max_policies") = std::size_t{10'000'000}, py::arg("use_param_info_gain") = false,
      py::arg("si_horizon") = 3, py::arg("si_policy_prune_threshold") = 1.0 / 16.0,
      py::arg("si_state_prune_threshold") = 1.0 / 16.0, py::arg("si_prune_penalty") = 512.0,
      py::arg("si_window") = 16.0, py::arg("si_reference") = false,
      py::arg("inductive") = std::vector<ep::DenseArray>{}, py::arg("prune_mass") = 0.0,
      "Policy inference from `qs`: a dict with num_policies, G and q_pi (per policy in "
      "construct_policies order; empty when there are more than max_policies and the tree "
      "planner does not materialise them, then materialized is False) and action_marginals "
      "(per factor, always exact). planner is 'tree', 'enumerate', 'si_pymdp' (pymdp.legacy's "
      "sophisticated inference) or 'si' (the in-depth search, with si_window); the si_* "
      "arguments are core::SophisticatedOptions', si_reference runs the reference search and "
      "`inductive` is the inductive-planning I (backwards_induction; SI planners only). "
      "use_param_info_gain adds the information gain of the model's pA and pB. prune_mass is "
      "core::PlannerOptions::prune_mass (0: exact): the classic planners' approximate mode, "
      "the cut of every node's belief in 'si', nothing in 'si_pymdp'.");

  m.def(
      "backwards_induction",
      [](const ep::Model& self, const std::vector<ep::DenseArray>& H, double threshold, int depth) {
        const core::Belief h = ep::ToVectors(H, "H");
        py::list out;
        for (const Eigen::MatrixXd& I : core::BackwardsInduction(self.model, h, threshold, depth)) {
          py::array_t<double> a(
              {static_cast<py::ssize_t>(I.rows()), static_cast<py::ssize_t>(I.cols())});
          for (Eigen::Index i = 0; i < I.rows(); ++i) {
            for (Eigen::Index j = 0; j < I.cols(); ++j) {
              a.mutable_data()[i * I.cols() + j] = I(i, j);
            }
          }
          out.append(std::move(a));
        }
        return out;
      },
      py::arg("model"), py::arg("H"), py::arg("threshold"), py::arg("depth"),
      "pymdp.legacy's backwards induction of the goal prior H (one vector per factor): per "
      "factor a (depth, num_states) array I[f] (core::BackwardsInduction). Raises ValueError.");
}

// Binds action_probabilities, construct_policies, num_policies, detect_components, load_model_file.
void BindTools(py::module_& m) {
  m.def(
      "action_probabilities",
      [](const std::vector<ep::DenseArray>& marginals, double alpha) {
        return ep::ToArrays(
            core::ActionProbabilities(ep::ToVectors(marginals, "marginals"), alpha));
      },
      py::arg("marginals"), py::arg("alpha"),
      "softmax(alpha log(marginal + 1e-16)) per factor: what stochastic selection samples from.");

  m.def(
      "construct_policies",
      [](const std::vector<int>& num_controls, int policy_len, std::size_t max_policies) {
        const std::vector<core::Policy> policies =
            core::ConstructPolicies(num_controls, policy_len, max_policies);
        py::list out;
        for (const core::Policy& p : policies) {
          py::array_t<long> a(
              {static_cast<py::ssize_t>(p.horizon), static_cast<py::ssize_t>(p.num_factors)});
          std::copy(p.actions.begin(), p.actions.end(), a.mutable_data());
          out.append(std::move(a));
        }
        return out;
      },
      py::arg("num_controls"), py::arg("policy_len"), py::arg("max_policies") = 10'000'000,
      "Every policy as a (policy_len, num_factors) int64 array, in pymdp's construct_policies "
      "order. Raises ValueError above max_policies.");

  m.def("num_policies", &core::NumPolicies, py::arg("num_controls"), py::arg("policy_len"),
        "prod(num_controls) ** policy_len, saturating at the largest size_t.");

  m.def(
      "detect_components",
      [](const ep::Model& self) { return core::DetectComponentSizes(self.model); },
      py::arg("model"),
      "The component sizes core::DetectComponentSizes finds in the model's A, or None.");

  m.def(
      "load_model_file",
      [](const std::string& path) {
        const ecaif::io::ModelFile file = ecaif::io::LoadModelFile(path);
        auto model = std::make_shared<ep::Model>();
        model->model = file.model;
        py::list steps;
        for (const auto& step : file.steps) steps.append(ep::StepDict(step));
        return py::make_tuple(model, ep::AgentArguments(file.options), steps);
      },
      py::arg("path"),
      "Reads a model file (docs/model-files.md): (Model, the agent's arguments as a dict, the "
      "steps as dicts of obs and the reference results they hold). Raises ValueError.");
}

}  // namespace

PYBIND11_MODULE(_ecaif, m) {
  m.doc() = "ecaif's discrete active-inference core (pymdp 0.0.7.1 numpy semantics)";
  // pybind11 takes a void(std::exception_ptr) translator: the pointer is passed by value
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ecaif::io::ModelFileError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  ModelClass model(
      m, "Model",
      "A validated generative model: A, B sparse over flat joint states, C, D, E, the "
      "component layout (stated, detected or none) and the Dirichlet concentrations pA, pB, pD "
      "(optional, on A's and B's patterns). Only learn_A, learn_B and learn_D change it (in "
      "place).");
  BindModelArrays(model);
  BindModelLearning(model);
  BindInference(m);
  BindPlanning(m);
  BindPlannerDefaults(m);
  BindTools(m);
}
