// The settings sections of the scenario format as field tables (scenario_fields.h): agent (the
// agents' parameters) and faults (grasp slip, observation faults, planner limit, disturbance).

#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/scenario_fields.h"

namespace ecaif::scenarios::internal {
namespace {

// --- agent ------------------------------------------------------------------

// auto, or true or false (agent.displaced_objects)
Codec<DisplacedObjects> DisplacedSetting() {
  return {[](const Context& ctx, const YAML::Node& node, const std::string& path) {
            bool on = false;
            if (node.IsScalar() && node.Scalar() == "auto") return DisplacedObjects::kAuto;
            if (!node.IsScalar() || !YAML::convert<bool>::decode(node, on)) {
              Fail(ctx, node,
                   "expected true, false or auto for " + path + ", found " + Found(node));
            }
            return on ? DisplacedObjects::kOn : DisplacedObjects::kOff;
          },
          [](YAML::Emitter& out, const DisplacedObjects& v) {
            out << (v == DisplacedObjects::kAuto ? "auto"
                    : v == DisplacedObjects::kOn ? "true"
                                                 : "false");
          }};
}

// true when the agents plan by sophisticated inference (si or si_pymdp)
bool UsesSi(const AgentSettings& a, const Scenario&) {
  return a.planner == core::PlannerKind::kSophisticated ||
         a.planner == core::PlannerKind::kSophisticatedPymdp;
}

const Fields<AgentSettings>& AgentFields() {
  using A = AgentSettings;
  static const Fields<A> fields = {
      Member("policy_len", Need::kOptional, &A::policy_len, Integer(1, 64)),
      Member("gamma", Need::kOptional, &A::gamma, RealIn(0.0, true, 1e9, false)),
      Member("alpha", Need::kOptional, &A::alpha, RealIn(0.0, true, 1e9, false)),
      Custom<A>(
          "selection", Need::kOptional,
          [](const KeyIn& k, Env&, A* a) {
            const std::string mode = ReadString(k.ctx, k.value, k.path);
            try {
              a->selection = core::ParseSelectionMode(mode);
            } catch (const std::invalid_argument&) {
              Fail(k.ctx, k.value,
                   "expected deterministic or stochastic for " + k.path + ", found '" + mode + "'");
            }
          },
          [](YAML::Emitter& out, const A& a, const Scenario&) {
            out << core::SelectionModeName(a.selection);
          }),
      Custom<A>(
          "planner", Need::kOptional,
          [](const KeyIn& k, Env&, A* a) {
            const std::string kind = ReadString(k.ctx, k.value, k.path);
            try {
              a->planner = core::ParsePlannerKind(kind);
            } catch (const std::invalid_argument&) {
              Fail(k.ctx, k.value,
                   "expected tree, enumerate, si or si_pymdp for " + k.path + ", found '" + kind +
                       "'");
            }
          },
          [](YAML::Emitter& out, const A& a, const Scenario&) {
            out << core::PlannerName(a.planner);
          }),
      // sophisticated inference's settings only with an SI planner, so that other runs write
      // what they wrote before it
      Member("si_horizon", Need::kOptional, &A::si_horizon, Integer(1, 64)).When(UsesSi),
      Member("si_window", Need::kOptional, &A::si_window, RealIn(1.0, false, 1e300, false))
          .When(UsesSi),
      Member("si_policy_prune_threshold", Need::kOptional, &A::si_policy_prune_threshold,
             Probability())
          .When(UsesSi),
      Member("si_state_prune_threshold", Need::kOptional, &A::si_state_prune_threshold,
             Probability())
          .When(UsesSi),
      Member("si_prune_penalty", Need::kOptional, &A::si_prune_penalty,
             RealIn(0.0, false, 1e300, false))
          .When(UsesSi),
      Member("use_utility", Need::kOptional, &A::use_utility, Boolean()),
      Member("use_states_info_gain", Need::kOptional, &A::use_states_info_gain, Boolean()),
      Member("a_noise", Need::kOptional, &A::a_noise, RealIn(0.0, false, 1.0, true)),
      Member("c_value", Need::kOptional, &A::c_value, Real()),
      // the approximate mode written only when on, so that an exact run writes what it wrote
      // before it
      Member("prune_mass", Need::kOptional, &A::prune_mass, RealIn(0.0, false, 1.0, true))
          .When([](const A& a, const Scenario&) { return a.prune_mass > 0; }),
      // the displaced-object setting only when it is not auto, and its probability only when
      // the models have those values
      Member("displaced_objects", Need::kOptional, &A::displaced_objects, DisplacedSetting())
          .When([](const A& a, const Scenario&) {
            return a.displaced_objects != DisplacedObjects::kAuto;
          }),
      Member("displacement_probability", Need::kOptional, &A::displacement_probability,
             RealIn(0.0, false, 1.0, true))
          .When([](const A&, const Scenario& s) { return ModelsDisplacedObjects(s); }),
      Member("drop_probability", Need::kOptional, &A::drop_probability,
             RealIn(0.0, false, 1.0, true))
          .When([](const A&, const Scenario& s) { return ModelsDisplacedObjects(s); }),
      // likewise the baseline's schedule only when it is not the paper's
      Custom<A>(
          "baseline_schedule", Need::kOptional,
          [](const KeyIn& k, Env&, A* a) {
            const std::string schedule = ReadString(k.ctx, k.value, k.path);
            if (schedule == "algorithm1") {
              a->baseline_schedule = BaselineSchedule::kAlgorithm1;
            } else if (schedule == "every_robot") {
              a->baseline_schedule = BaselineSchedule::kEveryRobot;
            } else {
              Fail(k.ctx, k.value,
                   "expected algorithm1 or every_robot for " + k.path + ", found '" + schedule +
                       "'");
            }
          },
          [](YAML::Emitter& out, const A& a, const Scenario&) {
            out << (a.baseline_schedule == BaselineSchedule::kEveryRobot ? "every_robot"
                                                                         : "algorithm1");
          })
          .When([](const A& a, const Scenario&) {
            return a.baseline_schedule == BaselineSchedule::kEveryRobot;
          }),
  };
  return fields;
}

// --- faults -----------------------------------------------------------------

const Fields<GraspSlipFault>& GraspSlipFields() {
  using G = GraspSlipFault;
  static const Fields<G> fields = {
      Member("probability", Need::kOptional, &G::probability, Probability()),
      Member("force_scale", Need::kOptional, &G::force_scale, RealIn(0.0, false, 1.0, true)),
      Member("duration", Need::kOptional, &G::duration, RealIn(0.0, true, 1e3, false)),
  };
  return fields;
}

const Fields<DisturbanceFault>& DisturbanceFields() {
  using D = DisturbanceFault;
  static const Fields<D> fields = {
      Member("probability", Need::kOptional, &D::probability, Probability()),
      Member("object_push", Need::kOptional, &D::object_push, RealIn(0.0, false, 1.0, false)),
      // a robot's name, or nothing (an empty name) for none
      Custom<D>(
          "robot", Need::kOptional,
          [](const KeyIn& k, Env& env, D* f) {
            const Scenario& s = *env.scenario;
            const std::string name =
                k.value.IsNull() ? std::string() : ReadString(k.ctx, k.value, k.path);
            f->robot = name.empty() ? -1 : FindRobot(s, name);
            if (!name.empty() && f->robot < 0) {
              std::vector<std::string> names;
              for (const Robot& r : s.robots) names.push_back(r.name);
              Fail(k.ctx, k.value,
                   "expected a robot name (" + Join(names) + ") or nothing for " + k.path +
                       ", found '" + name + "'");
            }
          },
          [](YAML::Emitter& out, const D& f, const Scenario& s) {
            out << (f.robot >= 0 ? s.robots[f.robot].name : std::string());
          })
          .Compared([](const D& a, const D& b) { return a.robot == b.robot; }),
      Member("joint_offset", Need::kOptional, &D::joint_offset, RealIn(0.0, false, 3.2, false)),
  };
  return fields;
}

const Fields<FaultSettings>& FaultFields() {
  using F = FaultSettings;
  static const Fields<F> fields = {
      Custom<F>(
          "grasp_slip", Need::kOptional,
          [](const KeyIn& k, Env& env, F* f) {
            ReadMap(k.ctx, k.value, k.path, GraspSlipFields(), env, &f->grasp_slip);
          },
          [](YAML::Emitter& out, const F& f, const Scenario& s) {
            SaveFields(out, GraspSlipFields(), f.grasp_slip, s, false);
          })
          .Compared([](const F& a, const F& b) {
            return Same(GraspSlipFields(), a.grasp_slip, b.grasp_slip);
          }),
      Member("observation_noise", Need::kOptional, &F::observation_noise, Probability()),
      Member("dropped_observations", Need::kOptional, &F::dropped_observations, Probability()),
      Member("planner_time_limit", Need::kOptional, &F::planner_time_limit,
             RealIn(0.0, false, 1e3, false)),
      Custom<F>(
          "disturbance", Need::kOptional,
          [](const KeyIn& k, Env& env, F* f) {
            ReadMap(k.ctx, k.value, k.path, DisturbanceFields(), env, &f->disturbance);
          },
          [](YAML::Emitter& out, const F& f, const Scenario& s) {
            SaveFields(out, DisturbanceFields(), f.disturbance, s, false);
          })
          .Compared([](const F& a, const F& b) {
            return Same(DisturbanceFields(), a.disturbance, b.disturbance);
          }),
  };
  return fields;
}

}  // namespace

void ParseAgent(const Context& ctx, const YAML::Node& node, AgentSettings* agent) {
  Env env;
  ReadMap(ctx, node, "agent", AgentFields(), env, agent);
}

void SaveAgent(YAML::Emitter& out, const Scenario& s) {
  SaveFields(out, AgentFields(), s.agent, s, false);
}

void ParseFaults(const Context& ctx, const YAML::Node& node, const Scenario& s,
                 FaultSettings* faults) {
  Env env;
  env.scenario = &s;
  ReadMap(ctx, node, "faults", FaultFields(), env, faults);
}

void SaveFaults(YAML::Emitter& out, const Scenario& s) {
  SaveFields(out, FaultFields(), s.faults, s, false);
}

bool DefaultFaults(const FaultSettings& f) { return Same(FaultFields(), f, FaultSettings{}); }

}  // namespace ecaif::scenarios::internal
