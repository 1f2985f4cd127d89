// The scenario format's top level (scenarios/scenario.h): its field table, the files a file
// extends, command-line overrides, LoadScenario, ParseScenario and SaveScenario. The sections'
// tables are in scenario_cell.cc, scenario_robots.cc, scenario_cases.cc, scenario_agent.cc and
// scenario_settings.cc (scenario_fields.h); the look-ups by name and the derived facts
// (TrueScenario) in scenario_lookups.cc.

#include "scenarios/scenario.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "scenarios/model_builder.h"
#include "scenarios/observation_model.h"
#include "scenarios/scenario_fields.h"
#include "scenarios/yaml_error.h"

namespace ecaif::scenarios {
namespace {

namespace fs = std::filesystem;
using internal::Context;
using internal::Custom;
using internal::Env;
using internal::Fail;
using internal::Field;
using internal::Fields;
using internal::Found;
using internal::KeyIn;
using internal::Member;
using internal::Need;
using internal::ParseState;

// Throws ScenarioError "LABEL:1:1: message".
[[noreturn]] void FailAtStart(const std::string& label, const std::string& message) {
  ThrowYamlError<ScenarioError>(label, YAML::Mark::null_mark(), message);
}

// A section written by `save` (each is a map or a list in the file).
template <typename Save>
typename Field<Scenario>::Save Section(Save save) {
  return [save](YAML::Emitter& out, const Scenario& s, const Scenario&) { save(out, s); };
}

// The top level's header: format, extends, name, description and scene.
Fields<Scenario> HeaderFields() {
  return {
      Custom<Scenario>(
          "format", Need::kRequired,
          [](const KeyIn& k, Env&, Scenario*) {
            const std::string format = internal::ReadString(k.ctx, k.value, k.path);
            if ((k.ctx.partial && !k.ctx.extending) || format != kScenarioFormat) {
              Fail(k.ctx, k.value,
                   "expected format " + std::string(kScenarioFormat) + ", found '" + format + "'");
            }
          },
          [](YAML::Emitter& out, const Scenario& s, const Scenario&) { out << s.format; }),
      // read by ParseText before the rest; never written (the saved file is resolved)
      Custom<Scenario>(
          "extends", Need::kOptional,
          [](const KeyIn& k, Env&, Scenario*) {
            if (!k.ctx.extending) {
              Fail(k.ctx, k.value,
                   "expected extends only at the top of a scenario file, found it in an override");
            }
          },
          nullptr),
      Member("name", Need::kRequired, &Scenario::name, internal::Name()),
      Member("description", Need::kOptional, &Scenario::description, internal::Text()),
      Member("scene", Need::kOptional, &Scenario::scene, internal::Path())
          .When([](const Scenario& s, const Scenario&) { return !s.scene.empty(); }),
  };
}

// The top level's cell and its cases: grid, robots, objects and cases (read last: they name
// the robots, objects and points).
Fields<Scenario> CellFields() {
  return {
      Custom<Scenario>(
          "grid", Need::kRequired,
          [](const KeyIn& k, Env&, Scenario* s) { internal::ParseGrid(k.ctx, k.value, &s->grid); },
          Section(internal::SaveGrid))
          .SaveRank(2),
      Custom<Scenario>(
          "robots", Need::kRequired,
          [](const KeyIn& k, Env&, Scenario* s) { internal::ParseRobots(k.ctx, k.value, s); },
          Section(internal::SaveRobots))
          .SaveRank(2),
      Custom<Scenario>(
          "objects", Need::kRequired,
          [](const KeyIn& k, Env&, Scenario* s) {
            // an extending file's list of objects replaces the base's, and then its cases must
            // too (theirs name the base's objects)
            Context ctx = k.ctx;
            if (k.ctx.extending && k.value.IsSequence()) {
              ctx.partial = false;
              const YAML::Node cases = k.map["cases"];
              if (!cases.IsDefined() || !cases.IsSequence()) {
                Fail(k.ctx, k.value,
                     "expected a list of cases in a file whose list of objects replaces the "
                     "base's, found " +
                         Found(cases));
              }
            }
            internal::ParseObjects(ctx, k.value, s);
          },
          Section(internal::SaveObjects))
          .SaveRank(2),
      Custom<Scenario>(
          "cases", Need::kRequired,
          [](const KeyIn& k, Env& env, Scenario*) {
            // an extending file's list of cases replaces the base's
            Context ctx = k.ctx;
            if (k.ctx.extending && k.value.IsSequence()) ctx.partial = false;
            internal::ParseCases(ctx, k.value, env.state);
          },
          Section(internal::SaveCases))
          .ParseRank(1)
          .SaveRank(4),
  };
}

// The top level's settings sections: agent, faults, unmodelled and observer.
Fields<Scenario> SettingsFields() {
  return {
      Custom<Scenario>(
          "agent", Need::kOptional,
          [](const KeyIn& k, Env&, Scenario* s) {
            internal::ParseAgent(k.ctx, k.value, &s->agent);
          },
          Section(internal::SaveAgent))
          .SaveRank(3),
      Custom<Scenario>(
          "faults", Need::kOptional,
          [](const KeyIn& k, Env&, Scenario* s) {
            internal::ParseFaults(k.ctx, k.value, *s, &s->faults);
          },
          Section(internal::SaveFaults))
          .When(
              [](const Scenario& s, const Scenario&) { return !internal::DefaultFaults(s.faults); })
          .SaveRank(3),
      Custom<Scenario>(
          "unmodelled", Need::kOptional,
          [](const KeyIn& k, Env&, Scenario* s) {
            internal::ParseUnmodelled(k.ctx, k.value, *s, &s->unmodelled);
          },
          Section(internal::SaveUnmodelled))
          .When([](const Scenario& s, const Scenario&) { return !s.unmodelled.empty(); })
          .SaveRank(3),
      Custom<Scenario>(
          "observer", Need::kOptional,
          [](const KeyIn& k, Env&, Scenario* s) {
            internal::ParseObserver(k.ctx, k.value, &s->observer);
          },
          Section(internal::SaveObserver))
          .When([](const Scenario& s, const Scenario&) {
            return !internal::DefaultObserver(s.observer);
          })
          .SaveRank(3),
  };
}

// The top level's seed of the first episode.
Fields<Scenario> SeedFields() {
  return {
      Custom<Scenario>(
          "seed", Need::kOptional,
          [](const KeyIn& k, Env&, Scenario* s) {
            std::uint64_t seed = 0;
            if (!k.value.IsScalar() || k.value.Scalar().rfind('-', 0) == 0 ||
                !YAML::convert<std::uint64_t>::decode(k.value, seed)) {
              Fail(k.ctx, k.value,
                   "expected a non-negative integer for seed, found " + Found(k.value));
            }
            s->seed = seed;
          },
          [](YAML::Emitter& out, const Scenario& s, const Scenario&) { out << s.seed; })
          .SaveRank(1),
  };
}

// The top level, in the order that messages list its keys. Cases are read last (they name the
// robots, objects and points); the saved file has seed after the header and cases at the end
// (the order run outputs always had).
const Fields<Scenario>& TopFields() {
  static const Fields<Scenario> fields =
      internal::Joined({HeaderFields(), CellFields(), SettingsFields(), SeedFields()});
  return fields;
}

void ParseTop(const Context& ctx, const YAML::Node& root, ParseState* state) {
  Env env;
  env.state = state;
  env.scenario = state->scenario;
  internal::CheckKeys(ctx, root, "the scenario", TopFields());
  internal::ParseFields(ctx, root, "the scenario", "", TopFields(), env, state->scenario);
}

void ApplyOverride(const std::string& text, const std::string& base_dir, ParseState* state) {
  Context ctx;
  ctx.label = "override \"" + text + "\"";
  ctx.base_dir = base_dir;
  ctx.partial = true;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    FailAtStart(ctx.label, "expected KEY=VALUE (e.g. agent.policy_len=3), found no '='");
  }
  const std::string key = text.substr(0, eq);
  ctx.column_offset = static_cast<int>(eq) + 1;
  YAML::Node node = internal::LoadYaml(ctx, text.substr(eq + 1));
  if (!node.IsDefined() || node.IsNull()) {
    // the start of the (empty) value, just after the '='
    internal::FailAt(ctx, YAML::Mark(), "expected a value after '=', found nothing");
  }
  // wrap the value in one map per segment, innermost first
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    segments.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const std::string& seg : segments) {
    if (seg.empty())
      FailAtStart(ctx.label, "expected KEY.KEY..., found an empty segment in '" + key + "'");
  }
  for (auto it = segments.rbegin(); it != segments.rend(); ++it) {
    YAML::Node wrapper(YAML::NodeType::Map);
    wrapper[*it] = node;
    node = wrapper;
  }
  ParseTop(ctx, node, state);
}

void FinishCases(const std::string& label, ParseState* state) {
  Scenario* s = state->scenario;
  for (std::size_t i = 0; i < s->cases.size(); ++i) {
    for (std::size_t r = 0; r < s->robots.size(); ++r) {
      if (!state->explicit_posture[i][r]) s->cases[i].postures[r] = s->robots[r].posture;
    }
    for (std::size_t o = 0; o < s->objects.size(); ++o) {
      if (!state->explicit_start[i][o]) s->cases[i].starts[o] = s->objects[o].start;
    }
    // two objects cannot start on one point
    const std::vector<int>& starts = s->cases[i].starts;
    for (std::size_t o = 0; o < starts.size(); ++o) {
      for (std::size_t q = 0; q < o; ++q) {
        if (starts[o] == starts[q]) {
          FailAtStart(label, "expected distinct starts in case " + s->cases[i].name + ", found " +
                                 s->objects[q].name + " and " + s->objects[o].name + " both at " +
                                 PointLabel(s->grid, starts[o]));
        }
      }
    }
  }
}

// Parses a scenario file's text into `state`: first the file it extends, if any (at most 8 deep),
// then the text itself, as a patch of it.
void ParseText(const std::string& yaml, const std::string& label, const std::string& base_dir,
               int depth, ParseState* state) {
  Context ctx;
  ctx.label = label;
  ctx.base_dir = base_dir;
  const YAML::Node root = internal::LoadYaml(ctx, yaml);
  if (!root.IsMap()) FailAtStart(label, "expected a map at the top level, found " + Found(root));
  if (YAML::Node extends = root["extends"]; extends.IsDefined()) {
    const std::string path =
        internal::ResolvePath(ctx, internal::ReadString(ctx, extends, "extends"));
    if (depth >= 8) Fail(ctx, extends, "expected at most 8 files extending each other, found more");
    // a regular file of a scenario's size (not a device, a folder or a pipe)
    std::error_code error;
    const bool regular = fs::is_regular_file(path, error);
    if (!regular || fs::file_size(path, error) > (16u << 20) || error) {
      Fail(ctx, extends,
           "expected a scenario file (a regular file of at most 16 MiB) to extend, found none "
           "at " +
               path);
    }
    std::ifstream in(path, std::ios::binary);
    if (!in)
      Fail(ctx, extends, "expected a readable scenario file to extend, found none at " + path);
    std::ostringstream text;
    text << in.rdbuf();
    ParseText(text.str(), path, fs::path(path).parent_path().string(), depth + 1, state);
    ctx.partial = true;
    ctx.extending = true;
  }
  ParseTop(ctx, root, state);
}

// fails unless no obstacle stands where an object starts or on a robot's home, and no robot's
// home is unreachable (the checks that need the whole scenario)
void CheckUnmodelled(const std::string& label, const Scenario& s) {
  const UnmodelledFacts& u = s.unmodelled;
  for (const int p : u.obstacles) {
    for (const Robot& r : s.robots) {
      if (r.home == p) {
        FailAtStart(label,
                    "expected unmodelled.obstacles to leave every robot's home free, found " +
                        PointLabel(s.grid, p) + ", the home of " + r.name);
      }
    }
    for (const Case& c : s.cases) {
      for (std::size_t o = 0; o < c.starts.size(); ++o) {
        if (c.starts[o] == p) {
          FailAtStart(label,
                      "expected unmodelled.obstacles to leave every object's start free, "
                      "found " +
                          PointLabel(s.grid, p) + ", where " + s.objects[o].name +
                          " starts in case " + c.name);
        }
      }
    }
  }
  for (std::size_t r = 0; r < u.unreachable.size(); ++r) {
    if (Contains(u.unreachable[r], s.robots[r].home)) {
      FailAtStart(label, "expected unmodelled.unreachable." + s.robots[r].name +
                             " to leave the robot's home out, found " +
                             PointLabel(s.grid, s.robots[r].home));
    }
  }
}

}  // namespace

Scenario ParseScenario(const std::string& yaml, const std::string& label,
                       const std::string& base_dir, const std::vector<std::string>& overrides) {
  Scenario scenario;
  ParseState state;
  state.scenario = &scenario;
  ParseText(yaml, label, base_dir, 0, &state);
  for (const std::string& text : overrides) ApplyOverride(text, base_dir, &state);
  FinishCases(label, &state);
  const core::PlannerKind planner = scenario.agent.planner;
  if ((planner == core::PlannerKind::kSophisticated ||
       planner == core::PlannerKind::kSophisticatedPymdp) &&
      (scenario.agent.policy_len != 1 || scenario.agent.policy_len_auto)) {
    FailAtStart(
        label,
        "expected agent.policy_len 1 with agent.planner " + core::PlannerName(planner) +
            " (the search plans one action per step, to a depth of "
            "agent.si_horizon), found policy_len " +
            (scenario.agent.policy_len_auto ? std::string("auto (use agent.si_horizon: auto)")
                                            : std::to_string(scenario.agent.policy_len)));
  }
  CheckUnmodelled(label, scenario);
  if (!scenario.agent.observation_model.empty()) {
    scenario.agent.observation_matrix =
        ReportedPointMatrix(LoadObservationModel(scenario.agent.observation_model, scenario.grid));
  }
  // an automatic horizon must reach every case's target within its bound
  for (const Case& c : scenario.cases) {
    try {
      PlanningHorizon(scenario, c);
    } catch (const ScenarioError& e) {
      FailAtStart(label, std::string("agent.") +
                             (scenario.agent.si_horizon_auto ? "si_horizon" : "policy_len") +
                             " auto: " + e.what());
    }
  }
  scenario.format = std::string(kScenarioFormat);
  return scenario;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) FailAtStart(path, "expected a readable scenario file, found none");
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path absolute = fs::absolute(path).lexically_normal();
  Scenario scenario = ParseScenario(text.str(), path, absolute.parent_path().string(), overrides);
  scenario.source = absolute.string();
  return scenario;
}

std::string SaveScenario(const Scenario& s) {
  YAML::Emitter out;
  internal::SaveFields(out, TopFields(), s, s, false);
  return std::string(out.c_str()) + "\n";
}

}  // namespace ecaif::scenarios
