#include "scenarios/model_agent.h"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "scenarios/optimal_agent.h"

namespace ecaif::scenarios {
namespace {

using Clock = std::chrono::steady_clock;

double Microseconds(Clock::duration d) {
  return std::chrono::duration<double, std::micro>(d).count();
}

// throws unless `models` has one model per robot of `scenario` (none for the optimal agent)
void CheckModels(const Scenario& scenario, const CaseModels& models) {
  const bool optimal = models.kind == AgentKind::kOptimal;
  const std::size_t expected = optimal ? 0 : scenario.robots.size();
  if (models.controllers.size() != expected) {
    throw std::invalid_argument("RunEpisode: expected one model per robot (" +
                                std::to_string(expected) + ", none for the optimal agent), found " +
                                std::to_string(models.controllers.size()));
  }
}

// SetTargets on a learner's own model, whose components and controls are `shape`'s
void SetLearnerTargets(const Scenario& scenario, const std::vector<int>& targets,
                       const ControllerModel& shape, core::GenerativeModel* model) {
  ControllerModel view;
  view.kind = shape.kind;
  view.controller = shape.controller;
  view.components = shape.components;
  view.controls = shape.controls;
  view.object_modalities = shape.object_modalities;
  std::swap(view.model, *model);
  SetTargets(scenario, targets, &view);
  std::swap(view.model, *model);
}

}  // namespace

CaseModels BuildCaseModels(const Scenario& scenario, const Case& c, AgentKind kind) {
  CaseModels models;
  models.kind = kind;
  if (kind == AgentKind::kOptimal) return models;
  models.horizon = PlanningHorizon(scenario, c);
  for (std::size_t r = 0; r < scenario.robots.size(); ++r) {
    models.controllers.push_back(BuildControllerModel(scenario, c, kind, static_cast<int>(r)));
    AddConcentrations(scenario.agent, &models.controllers.back().model);
  }
  return models;
}

std::shared_ptr<const ModelsByCase> BuildModelsByCase(const Scenario& scenario,
                                                      const std::vector<Case>& cases,
                                                      AgentKind kind) {
  auto models = std::make_shared<ModelsByCase>();
  for (const Case& c : cases) {
    models->emplace(c.name, std::make_shared<const CaseModels>(BuildCaseModels(scenario, c, kind)));
  }
  return models;
}

ModelAgent::ModelAgent(const Scenario& scenario, std::string name,
                       std::shared_ptr<const ModelsByCase> models)
    : scenario_(scenario),
      name_(std::move(name)),
      models_(std::move(models)),
      options_(MakeAgentOptions(scenario)) {
  if (!models_) throw std::invalid_argument("ModelAgent: no models");
  for (const auto& [case_name, case_models] : *models_) {
    if (!case_models || case_models->kind == AgentKind::kOptimal) {
      throw std::invalid_argument(
          "ModelAgent: expected the models of EC-AIF or a baseline for "
          "case " +
          case_name);
    }
    CheckModels(scenario_, *case_models);
  }
}

void ModelAgent::Reset(const Case& c, std::uint64_t seed) { ResetTrial(c, seed, 1); }

void ModelAgent::ResetTrial(const Case& c, std::uint64_t seed, int trial) {
  const auto found = models_->find(c.name);
  if (found == models_->end()) {
    throw std::invalid_argument("ModelAgent: no models for case " + c.name);
  }
  case_models_ = found->second.get();
  // the case's horizon (models built without BuildCaseModels have none: the file's)
  options_ = case_models_->horizon > 0 ? MakeAgentOptions(scenario_, case_models_->horizon)
                                       : MakeAgentOptions(scenario_);
  every_robot_ = case_models_->kind == AgentKind::kBaselineEveryRobot ||
                 (case_models_->kind == AgentKind::kBaseline &&
                  scenario_.agent.baseline_schedule == BaselineSchedule::kEveryRobot);
  const std::size_t n = case_models_->controllers.size();
  controllers_.assign(n, nullptr);
  for (std::size_t i = 0; i < n; ++i) controllers_[i] = &case_models_->controllers[i];
  rewritten_.assign(n, std::nullopt);
  beliefs_.assign(n, core::AgentBeliefs{});
  rng_.seed(seed);
  if (!scenario_.agent.learns()) return;
  last_decided_.assign(n, -1);
  if (trial <= 1) {
    learners_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      learners_.push_back(core::MakeLearner(case_models_->controllers[i].model));
    }
    learners_case_ = c.name;
    return;
  }
  if (learners_case_ != c.name || learners_.size() != n) {
    throw std::invalid_argument("ModelAgent: trial " + std::to_string(trial) + " of case " +
                                c.name + " follows no trial of that case");
  }
  for (std::size_t i = 0; i < n; ++i) {
    core::BeginTrial(learners_[i], options_.learning);
    SetLearnerTargets(scenario_, c.targets, case_models_->controllers[i], &learners_[i].model);
  }
}

void ModelAgent::Act(const TimestepStart& start, AgentCell& cell) {
  // a new target rewrites every controller's C (an episode-local copy of its model, or the
  // learner's own)
  const bool learning = !learners_.empty();
  for (const Event& e : start.events) {
    if (e.kind != EventKind::kSetTarget) continue;
    for (std::size_t i = 0; i < controllers_.size(); ++i) {
      if (learning) {
        SetLearnerTargets(scenario_, start.targets, case_models_->controllers[i],
                          &learners_[i].model);
        continue;
      }
      if (!rewritten_[i]) rewritten_[i] = case_models_->controllers[i];
      SetTargets(scenario_, start.targets, &*rewritten_[i]);
      controllers_[i] = &*rewritten_[i];
    }
  }
  // observe o_tau, then the controllers in order until one moves (algorithm1), or every
  // controller, each observing afresh after the moves before it (every_robot)
  WorldObservation obs = cell.Observe();
  bool moved = false;
  for (std::size_t i = 0; i < controllers_.size(); ++i) {
    if (every_robot_ && moved) obs = cell.Observe();
    const ControllerModel& cm = *controllers_[i];
    const core::Observation o = ToModelObservation(cm, obs);
    const Clock::time_point t0 = Clock::now();
    core::Decision d;
    if (learning) {
      // a step it did not see teaches it nothing
      core::LearnerState& learner = learners_[i];
      if (last_decided_[i] != start.timestep - 1) learner.last_step_known = false;
      d = core::LearnAndDecide(learner, options_, o, rng_);
      core::RememberLearned(learner, d, d.action);
      last_decided_[i] = start.timestep;
    } else {
      d = core::Decide(cm.model, options_, beliefs_[i], o, rng_);
      // its own choice forms its next prior (pymdp Agent.action)
      beliefs_[i] = core::Remember(d, d.action);
    }
    const double latency_us = Microseconds(Clock::now() - t0);

    DecisionRecord rec;
    rec.timestep = start.timestep;
    rec.controller = cm.controller;
    rec.action = cm.controls[static_cast<std::size_t>(d.action[0])];
    rec.probability = d.policies.action_marginals[0](d.action[0]);
    rec.G = d.policies.first_action_best_G(static_cast<Eigen::Index>(d.joint_action));
    rec.latency_us = latency_us;
    if (rec.action.robot != cm.controller || rec.action.is_stop()) {
      cell.Record(rec);
      continue;
    }
    cell.Send(rec);
    moved = true;
    if (!every_robot_ || cell.episode_over()) break;
  }
}

std::unique_ptr<Agent> MakeBuiltinAgent(const Scenario& scenario, const Case& c,
                                        const CaseModels& models) {
  CheckModels(scenario, models);
  if (models.kind == AgentKind::kOptimal) return std::make_unique<OptimalAgent>(scenario);
  auto by_case = std::make_shared<ModelsByCase>();
  // not owned: the caller keeps `models` alive
  by_case->emplace(c.name,
                   std::shared_ptr<const CaseModels>(std::shared_ptr<const CaseModels>(), &models));
  return std::make_unique<ModelAgent>(scenario, AgentKindName(models.kind), std::move(by_case));
}

}  // namespace ecaif::scenarios
