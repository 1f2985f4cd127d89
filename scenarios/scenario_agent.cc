// The agent section of the scenario format as a field table (scenario_fields.h): the agents'
// parameters (AgentSettings, scenarios/scenario_settings.h) in three groups of keys: planning,
// the models, and learning. Split from scenario_settings.cc, which holds the other settings
// sections.

#include <stdexcept>
#include <string>

#include "scenarios/scenario_fields.h"

namespace ecaif::scenarios::internal {
namespace {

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

// a planning horizon: an integer in [1, 64], or auto (the horizon PlanningHorizon chooses per
// case, scenarios/model_builder.h); `value` keeps its default under auto, as the least horizon
Field<AgentSettings> HorizonField(const char* key, int AgentSettings::*value,
                                  bool AgentSettings::*automatic) {
  return Custom<AgentSettings>(
      key, Need::kOptional,
      [value, automatic](const KeyIn& k, Env&, AgentSettings* a) {
        if (k.value.IsScalar() && k.value.Scalar() == "auto") {
          a->*automatic = true;
          return;
        }
        if (!k.value.IsScalar()) {
          Fail(
              k.ctx, k.value,
              "expected an integer in [1, 64] or auto for " + k.path + ", found " + Found(k.value));
        }
        a->*value = ReadInt(k.ctx, k.value, k.path, 1, 64);
        a->*automatic = false;
      },
      [value, automatic](YAML::Emitter& out, const AgentSettings& a, const Scenario&) {
        if (a.*automatic) {
          out << "auto";
        } else {
          out << a.*value;
        }
      });
}

// true when the agents plan by sophisticated inference (si or si_pymdp)
bool UsesSi(const AgentSettings& a, const Scenario&) {
  return a.planner == core::PlannerKind::kSophisticated ||
         a.planner == core::PlannerKind::kSophisticatedPymdp;
}

// How the agents plan and select: the horizon, the precisions, the selection, the planner and
// sophisticated inference's settings.
Fields<AgentSettings> PlanningFields() {
  using A = AgentSettings;
  return {
      HorizonField("policy_len", &A::policy_len, &A::policy_len_auto),
      // the bound of an automatic horizon only with one, so that other runs write what they
      // wrote before it
      Member("auto_horizon_max", Need::kOptional, &A::auto_horizon_max, Integer(1, 64))
          .When([](const A& a, const Scenario&) { return a.policy_len_auto || a.si_horizon_auto; }),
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
      HorizonField("si_horizon", &A::si_horizon, &A::si_horizon_auto).When(UsesSi),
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
  };
}

// agent.prune_mass: auto (the default) or a number in [0, 1); the approximate mode written only
// when the file chose it, so that a run on auto writes what it wrote before auto
Field<AgentSettings> PruneMassField() {
  using A = AgentSettings;
  return Custom<A>(
             "prune_mass", Need::kOptional,
             [](const KeyIn& k, Env&, A* a) {
               if (k.value.IsScalar() && k.value.Scalar() == "auto") {
                 a->prune_mass_auto = true;
                 a->prune_mass = 0.0;
                 return;
               }
               double number = 0.0;
               if (!k.value.IsScalar() || !YAML::convert<double>::decode(k.value, number)) {
                 Fail(k.ctx, k.value,
                      "expected a number in [0, 1) or auto for " + k.path + ", found " +
                          Found(k.value));
               }
               a->prune_mass = ReadDoubleIn(k.ctx, k.value, k.path, 0.0, false, 1.0, true);
               a->prune_mass_auto = false;
             },
             [](YAML::Emitter& out, const A& a, const Scenario&) {
               out << FormatDouble(a.prune_mass);
             })
      .When([](const A& a, const Scenario&) { return !a.prune_mass_auto; });
}

// agent.drop_landing: anywhere or near_path, written when the models have displaced-object values
Field<AgentSettings> DropLandingField() {
  using A = AgentSettings;
  return Custom<A>(
             "drop_landing", Need::kOptional,
             [](const KeyIn& k, Env&, A* a) {
               const std::string landing = ReadString(k.ctx, k.value, k.path);
               if (landing == "near_path") {
                 a->drop_landing = DropLanding::kNearPath;
               } else if (landing == "anywhere") {
                 a->drop_landing = DropLanding::kAnywhere;
               } else {
                 Fail(k.ctx, k.value,
                      "expected anywhere or near_path for " + k.path + ", found '" + landing + "'");
               }
             },
             [](YAML::Emitter& out, const A& a, const Scenario&) {
               out << (a.drop_landing == DropLanding::kNearPath ? "near_path" : "anywhere");
             })
      .When([](const A&, const Scenario& s) { return ModelsDisplacedObjects(s); });
}

// What the models hold: the expected-free-energy terms, the observation model and its noise,
// the preference and the approximate mode.
Fields<AgentSettings> ModelFields() {
  using A = AgentSettings;
  return {
      Member("use_utility", Need::kOptional, &A::use_utility, Boolean()),
      Member("use_states_info_gain", Need::kOptional, &A::use_states_info_gain, Boolean()),
      Member("a_noise", Need::kOptional, &A::a_noise, RealIn(0.0, false, 1.0, true)),
      Member("c_value", Need::kOptional, &A::c_value, Real()),
      // a fitted observation model only when one is named (ParseScenario reads the file)
      Member("observation_model", Need::kOptional, &A::observation_model, Path())
          .When([](const A& a, const Scenario&) { return !a.observation_model.empty(); }),
      PruneMassField(),
  };
}

// Displaced objects: whether the models have the values, and the unintended changes they expect
// (displacements, drops and where a drop lands).
Fields<AgentSettings> DisplacedObjectFields() {
  using A = AgentSettings;
  return {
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
      DropLandingField(),
      Member("drop_radius", Need::kOptional, &A::drop_radius, RealIn(0.0, true, 1e9, false))
          .When([](const A& a, const Scenario& s) {
            return ModelsDisplacedObjects(s) && a.drop_landing == DropLanding::kNearPath;
          }),
  };
}

// The agent-centric baseline's schedule.
Fields<AgentSettings> BaselineFields() {
  using A = AgentSettings;
  return {
      // the baseline's schedule only when it is not the paper's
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
}

// The failure prior and parameter learning: b_noise, what is learned, its rates and priors.
Fields<AgentSettings> LearningFields() {
  using A = AgentSettings;
  return {
      // the failure prior and learning only when on, so that other runs write what they wrote
      // before them
      Member("b_noise", Need::kOptional, &A::b_noise, RealIn(0.0, false, 1.0, true))
          .When([](const A& a, const Scenario&) { return a.b_noise > 0; }),
      Member("learn_A", Need::kOptional, &A::learn_A, Boolean())
          .When([](const A& a, const Scenario&) { return a.learn_A; }),
      Member("learn_B", Need::kOptional, &A::learn_B, Boolean())
          .When([](const A& a, const Scenario&) { return a.learn_B; }),
      Member("learn_D", Need::kOptional, &A::learn_D, Boolean())
          .When([](const A& a, const Scenario&) { return a.learn_D; }),
      Member("lr_pA", Need::kOptional, &A::lr_pA, RealIn(0.0, false, 1e9, false))
          .When([](const A& a, const Scenario&) { return a.learn_A; }),
      Member("lr_pB", Need::kOptional, &A::lr_pB, RealIn(0.0, false, 1e9, false))
          .When([](const A& a, const Scenario&) { return a.learn_B; }),
      Member("lr_pD", Need::kOptional, &A::lr_pD, RealIn(0.0, false, 1e9, false))
          .When([](const A& a, const Scenario&) { return a.learn_D; }),
      Member("pA_scale", Need::kOptional, &A::pA_scale, RealIn(0.0, true, 1e9, false))
          .When([](const A& a, const Scenario&) { return a.learn_A; }),
      Member("pB_scale", Need::kOptional, &A::pB_scale, RealIn(0.0, true, 1e9, false))
          .When([](const A& a, const Scenario&) { return a.learn_B; }),
      Member("pD_scale", Need::kOptional, &A::pD_scale, RealIn(0.0, true, 1e9, false))
          .When([](const A& a, const Scenario&) { return a.learn_D; }),
      Member("use_param_info_gain", Need::kOptional, &A::use_param_info_gain, Boolean())
          .When([](const A& a, const Scenario&) { return a.use_param_info_gain; }),
  };
}

// The agent section, in the order that messages list its keys.
const Fields<AgentSettings>& AgentFields() {
  static const Fields<AgentSettings> fields =
      Joined({PlanningFields(), ModelFields(), DisplacedObjectFields(), BaselineFields(),
              LearningFields()});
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

}  // namespace ecaif::scenarios::internal
