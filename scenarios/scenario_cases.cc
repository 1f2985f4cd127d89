// The cases section of the scenario format as field tables (scenario_fields.h): a case (its
// targets, starts, postures and the rest) and its events, with the named list that an override or
// an extending file patches by name.

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "scenarios/scenario_fields.h"

namespace ecaif::scenarios::internal {
namespace {

// Reads the posture name at `node` (path `path`) as a posture of `robot`; fails naming its
// postures' owner when it has none of that name.
int ReadPostureOf(const Context& ctx, const YAML::Node& node, const Robot& robot,
                  const std::string& path) {
  const std::string name = ReadString(ctx, node, path);
  const int posture = FindPosture(robot, name);
  if (posture < 0) {
    Fail(ctx, node,
         "expected a posture of " + robot.name + " for " + path + ", found '" + name + "'");
  }
  return posture;
}

// What the keys of a map from names (a case's targets, starts and postures) name.
enum class Named { kRobot, kObject };

// One key of a map from names: the name, the index of the robot or object it names and the
// path of its value (PATH.NAME).
struct NamedKey {
  std::string name;
  int index = -1;
  std::string path;
};

// Reads the key `key` of the map at `path` as the name of a robot or an object of `s`; fails
// when `s` has none of that name or when its index is in `seen` already (it joins `seen`).
NamedKey ReadNamedKey(const Context& ctx, const YAML::Node& key, const std::string& path,
                      Named named, const Scenario& s, std::set<int>* seen) {
  const bool robot = named == Named::kRobot;
  NamedKey out;
  out.name = ReadString(ctx, key, path);
  out.index = robot ? FindRobot(s, out.name) : FindObject(s, out.name);
  if (out.index < 0) {
    Fail(ctx, key,
         std::string(robot ? "expected a robot name in " : "expected an object name in ") + path +
             ", found '" + out.name + "'");
  }
  if (!seen->insert(out.index).second) {
    Fail(ctx, key,
         std::string(robot ? "expected each robot once in " : "expected each object once in ") +
             path + ", found '" + out.name + "' twice");
  }
  out.path = path + "." + out.name;
  return out;
}

// --- events -----------------------------------------------------------------

// set_posture: {robot, posture}
const Fields<Event>& SetPostureFields() {
  static const Fields<Event> fields = {
      Custom<Event>(
          "robot", Need::kAlways,
          [](const KeyIn& k, Env& env, Event* e) {
            const std::string name = ReadString(k.ctx, k.value, k.path);
            e->robot = FindRobot(*env.scenario, name);
            if (e->robot < 0) {
              Fail(k.ctx, k.value,
                   "expected a robot name for " + k.path + ", found '" + name + "'");
            }
          },
          [](YAML::Emitter& out, const Event& e, const Scenario& s) {
            out << s.robots[e.robot].name;
          }),
      Custom<Event>(
          "posture", Need::kAlways,
          [](const KeyIn& k, Env& env, Event* e) {
            e->posture = ReadPostureOf(k.ctx, k.value, env.scenario->robots[e->robot], k.path);
          },
          [](YAML::Emitter& out, const Event& e, const Scenario& s) {
            out << s.robots[e.robot].postures[e.posture].name;
          }),
  };
  return fields;
}

// reads set_target and set_posture, exactly one of which an event has
void ParseEventKind(const KeyIn& k, Env& env, Event* event) {
  const Context& ctx = k.ctx;
  const Scenario& s = *env.scenario;
  const YAML::Node target = k.map["set_target"];
  const YAML::Node posture = k.map["set_posture"];
  if (target.IsDefined() == posture.IsDefined()) {
    Fail(ctx, k.map,
         "expected exactly one of set_target, set_posture in " + k.map_path + ", found " +
             (target.IsDefined() ? "both" : "neither"));
  }
  if (posture.IsDefined()) {
    event->kind = EventKind::kSetPosture;
    ReadMap(ctx, posture, k.map_path + ".set_posture", SetPostureFields(), env, event);
    return;
  }
  event->kind = EventKind::kSetTarget;
  // a point (the first object's new target) or {OBJECT: point}
  if (!target.IsMap()) {
    event->object = 0;
    event->point = ReadPoint(ctx, target, s.grid, k.path);
    return;
  }
  if (target.size() != 1) {
    Fail(ctx, target,
         "expected a point or one entry {OBJECT: point} for " + k.path + ", found " +
             std::to_string(target.size()) + " entries");
  }
  const auto item = *target.begin();
  const std::string object = ReadString(ctx, item.first, k.path);
  event->object = FindObject(s, object);
  if (event->object < 0) {
    Fail(ctx, item.first, "expected an object name in " + k.path + ", found '" + object + "'");
  }
  event->point = ReadPoint(ctx, item.second, s.grid, k.path + "." + object);
}

const Fields<Event>& EventFields() {
  static const Fields<Event> fields = {
      Member("at", Need::kAlways, &Event::at, Integer(1, 1 << 30)),
      // a point when the scenario has one object, else {OBJECT: point}
      Custom<Event>("set_target", Need::kRead, ParseEventKind,
                    [](YAML::Emitter& out, const Event& e, const Scenario& s) {
                      if (s.objects.size() == 1) {
                        out << PointLabel(s.grid, e.point);
                      } else {
                        out << YAML::BeginMap << YAML::Key << s.objects[e.object].name
                            << YAML::Value << PointLabel(s.grid, e.point) << YAML::EndMap;
                      }
                    })
          .When([](const Event& e, const Scenario&) { return e.kind == EventKind::kSetTarget; }),
      // read with set_target
      Custom<Event>("set_posture", Need::kOptional, nullptr,
                    [](YAML::Emitter& out, const Event& e, const Scenario& s) {
                      SaveFields(out, SetPostureFields(), e, s, false);
                    })
          .When([](const Event& e, const Scenario&) { return e.kind == EventKind::kSetPosture; }),
  };
  return fields;
}

// --- cases ------------------------------------------------------------------

// `target: P` (the first object's) or `targets: {OBJECT: P, ...}`; a file's case gives one of
// them, an override either
void ParseTargets(const KeyIn& k, Env& env, Case* c) {
  const Context& ctx = k.ctx;
  const Scenario& s = *env.scenario;
  const YAML::Node& node = k.map;
  const std::string& path = k.map_path;
  const YAML::Node target = node["target"];
  const YAML::Node targets = node["targets"];
  if (target.IsDefined() && targets.IsDefined()) {
    Fail(ctx, targets, "expected one of target, targets in " + path + ", found both");
  }
  if (!ctx.partial && !target.IsDefined() && !targets.IsDefined()) {
    Fail(ctx, node, "expected key 'target' (or 'targets') in " + path + ", found none");
  }
  if (target.IsDefined()) c->targets[0] = ReadPoint(ctx, target, s.grid, path + ".target");
  if (targets.IsDefined()) {
    if (!targets.IsMap() || targets.size() == 0) {
      Fail(ctx, targets,
           "expected a map from object name to grid point for " + path + ".targets, found " +
               Found(targets));
    }
    if (!ctx.partial) c->targets.assign(s.objects.size(), kNoTarget);
    const std::string targets_path = path + ".targets";
    std::set<int> seen;
    for (const auto& item : targets) {
      const NamedKey object = ReadNamedKey(ctx, item.first, targets_path, Named::kObject, s, &seen);
      c->targets[object.index] = ReadPoint(ctx, item.second, s.grid, object.path);
    }
  }
  // two objects cannot rest on one point
  const YAML::Node at = targets.IsDefined() ? targets : target.IsDefined() ? target : node;
  for (std::size_t o = 0; o < c->targets.size(); ++o) {
    for (std::size_t q = 0; q < o; ++q) {
      if (c->targets[o] != kNoTarget && c->targets[o] == c->targets[q]) {
        Fail(ctx, at,
             "expected distinct targets in " + path + ", found " + s.objects[q].name + " and " +
                 s.objects[o].name + " both at " + PointLabel(s.grid, c->targets[o]));
      }
    }
  }
}

void ParseCasePostures(const KeyIn& k, Env& env, Case* c) {
  const Context& ctx = k.ctx;
  const Scenario& s = *env.scenario;
  if (!k.value.IsMap()) {
    Fail(ctx, k.value,
         "expected a map from robot name to posture for " + k.path + ", found " + Found(k.value));
  }
  std::set<int> seen;
  for (const auto& item : k.value) {
    const NamedKey robot = ReadNamedKey(ctx, item.first, k.path, Named::kRobot, s, &seen);
    c->postures[robot.index] = ReadPostureOf(ctx, item.second, s.robots[robot.index], robot.path);
    (*env.explicit_posture)[robot.index] = true;
  }
}

void ParseStarts(const KeyIn& k, Env& env, Case* c) {
  const Context& ctx = k.ctx;
  const Scenario& s = *env.scenario;
  if (!k.value.IsMap()) {
    Fail(ctx, k.value,
         "expected a map from object name to grid point for " + k.path + ", found " +
             Found(k.value));
  }
  std::set<int> seen;
  for (const auto& item : k.value) {
    const NamedKey object = ReadNamedKey(ctx, item.first, k.path, Named::kObject, s, &seen);
    c->starts[object.index] = ReadPoint(ctx, item.second, s.grid, object.path);
    (*env.explicit_start)[object.index] = true;
  }
}

void ParseEvents(const KeyIn& k, Env& env, Case* c) {
  if (!k.value.IsSequence()) {
    Fail(k.ctx, k.value, "expected a list of events for " + k.path + ", found " + Found(k.value));
  }
  c->events.clear();
  for (std::size_t i = 0; i < k.value.size(); ++i) {
    Event event;
    ReadMap(k.ctx, k.value[i], k.path + "[" + std::to_string(i) + "]", EventFields(), env, &event);
    c->events.push_back(event);
  }
}

// A case. T and success_tolerance are read before postures, starts and events, postures before
// starts (the order of their checks); target and targets are written by the number of objects.
const Fields<Case>& CaseFields() {
  static const Fields<Case> fields = {
      ListName(&Case::name),
      Member("description", Need::kOptional, &Case::description, Text())
          .When([](const Case& c, const Scenario&) { return !c.description.empty(); }),
      Custom<Case>("target", Need::kRead, ParseTargets,
                   [](YAML::Emitter& out, const Case& c, const Scenario& s) {
                     out << PointLabel(s.grid, c.targets[0]);
                   })
          .When([](const Case&, const Scenario& s) { return s.objects.size() == 1; }),
      // read with target
      Custom<Case>("targets", Need::kOptional, nullptr,
                   [](YAML::Emitter& out, const Case& c, const Scenario& s) {
                     out << YAML::Flow << YAML::BeginMap;
                     for (std::size_t o = 0; o < s.objects.size(); ++o) {
                       if (c.targets[o] == kNoTarget) continue;
                       out << YAML::Key << s.objects[o].name << YAML::Value
                           << PointLabel(s.grid, c.targets[o]);
                     }
                     out << YAML::EndMap;
                   })
          .When([](const Case&, const Scenario& s) { return s.objects.size() != 1; }),
      Custom<Case>("starts", Need::kOptional, ParseStarts,
                   [](YAML::Emitter& out, const Case& c, const Scenario& s) {
                     out << YAML::Flow << YAML::BeginMap;
                     for (std::size_t o = 0; o < s.objects.size(); ++o) {
                       out << YAML::Key << s.objects[o].name << YAML::Value
                           << PointLabel(s.grid, c.starts[o]);
                     }
                     out << YAML::EndMap;
                   })
          .ParseRank(2),
      Custom<Case>("postures", Need::kOptional, ParseCasePostures,
                   [](YAML::Emitter& out, const Case& c, const Scenario& s) {
                     out << YAML::Flow << YAML::BeginMap;
                     for (std::size_t r = 0; r < s.robots.size(); ++r) {
                       out << YAML::Key << s.robots[r].name << YAML::Value
                           << s.robots[r].postures[c.postures[r]].name;
                     }
                     out << YAML::EndMap;
                   })
          .ParseRank(1),
      Custom<Case>("events", Need::kOptional, ParseEvents,
                   [](YAML::Emitter& out, const Case& c, const Scenario& s) {
                     out << YAML::BeginSeq;
                     for (const Event& e : c.events) SaveFields(out, EventFields(), e, s, true);
                     out << YAML::EndSeq;
                   })
          .ParseRank(2),
      Member("T", Need::kRequired, &Case::T, Integer(1, 1 << 20)),
      Member("success_tolerance", Need::kRequired, &Case::success_tolerance,
             RealIn(0.0, true, 1e3, false)),
  };
  return fields;
}

void ParseCase(const Context& ctx, const YAML::Node& node, const Scenario& s,
               const std::string& path, Case* c, std::vector<bool>* explicit_posture,
               std::vector<bool>* explicit_start) {
  Env env;
  env.scenario = &s;
  env.explicit_posture = explicit_posture;
  env.explicit_start = explicit_start;
  ReadMap(ctx, node, path, CaseFields(), env, c);
  // every event must fall inside the episode: tau = 1 .. T-1 (tau = 0 is the initial state)
  const YAML::Node events = node["events"];
  const YAML::Node T = node["T"];
  for (std::size_t i = 0; i < c->events.size(); ++i) {
    if (c->events[i].at > c->T - 1) {
      const YAML::Node at = events.IsDefined() ? events[i]["at"] : (T.IsDefined() ? T : node);
      Fail(ctx, at,
           "expected every event of " + c->name + " at a timestep in [1, T-1] = [1, " +
               std::to_string(c->T - 1) + "], found an event at " +
               std::to_string(c->events[i].at));
    }
  }
}

}  // namespace

void ParseCases(const Context& ctx, const YAML::Node& node, ParseState* state) {
  Scenario* s = state->scenario;
  if (ctx.partial) {
    if (!node.IsMap()) Fail(ctx, node, "expected cases.NAME.KEY, found " + Found(node));
    for (const auto& item : node) {
      const std::string name = ReadString(ctx, item.first, "cases");
      auto it = std::find_if(s->cases.begin(), s->cases.end(),
                             [&](const Case& c) { return c.name == name; });
      if (it == s->cases.end()) Fail(ctx, item.first, "expected a case name, found '" + name + "'");
      const auto index = static_cast<std::size_t>(it - s->cases.begin());
      std::vector<bool> explicit_posture = state->explicit_posture[index];
      std::vector<bool> explicit_start = state->explicit_start[index];
      ParseCase(ctx, item.second, *s, "cases." + name, &*it, &explicit_posture, &explicit_start);
      state->explicit_posture[index] = explicit_posture;
      state->explicit_start[index] = explicit_start;
    }
    return;
  }
  if (!node.IsSequence() || node.size() == 0) {
    Fail(ctx, node, "expected a non-empty list of cases, found " + Found(node));
  }
  s->cases.assign(node.size(), Case{});
  state->explicit_posture.assign(node.size(), std::vector<bool>(s->robots.size(), false));
  state->explicit_start.assign(node.size(), std::vector<bool>(s->objects.size(), false));
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = "cases[" + std::to_string(i) + "]";
    Case& c = s->cases[i];
    c.postures.assign(s->robots.size(), 0);
    c.starts.assign(s->objects.size(), 0);
    c.targets.assign(s->objects.size(), kNoTarget);
    std::vector<bool> explicit_posture(s->robots.size(), false);
    std::vector<bool> explicit_start(s->objects.size(), false);
    ParseCase(ctx, node[i], *s, path, &c, &explicit_posture, &explicit_start);
    state->explicit_posture[i] = explicit_posture;
    state->explicit_start[i] = explicit_start;
    for (std::size_t j = 0; j < i; ++j) {
      if (s->cases[j].name == c.name) {
        Fail(ctx, node[i]["name"], "expected a unique case name, found '" + c.name + "' twice");
      }
    }
  }
}

void SaveCases(YAML::Emitter& out, const Scenario& s) {
  out << YAML::BeginSeq;
  for (const Case& c : s.cases) SaveFields(out, CaseFields(), c, s, false);
  out << YAML::EndSeq;
}

}  // namespace ecaif::scenarios::internal
