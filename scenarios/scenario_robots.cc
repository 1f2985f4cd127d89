// The robots section of the scenario format, each map as one field table (scenario_fields.h): a
// robot, its base, safety zone and postures (keep-outs), with the named lists of robots and
// postures that an override or an extending file patches by name.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scenarios/scenario_fields.h"

namespace ecaif::scenarios::internal {
namespace {

// --- robots -----------------------------------------------------------------

// a robot's base pose: xyz, and rpy (0 when not given)
const Fields<Robot>& BaseFields() {
  static const Fields<Robot> fields = {
      Member("xyz", Need::kRequiredRead, &Robot::base_xyz, Numbers<3>()),
      Member("rpy", Need::kOptional, &Robot::base_rpy, Numbers<3>()),
  };
  return fields;
}

// a bound of a safety zone, written only when finite (an absent bound is infinite)
Field<SafetyZone> Bound(const char* key, double SafetyZone::*member) {
  return Member(key, Need::kOptional, member, Real())
      .When([member](const SafetyZone& z, const Scenario&) { return std::isfinite(z.*member); });
}

const Fields<SafetyZone>& SafetyZoneFields() {
  static const Fields<SafetyZone> fields = {
      Bound("x_min", &SafetyZone::x_min),
      Bound("x_max", &SafetyZone::x_max),
      Bound("y_min", &SafetyZone::y_min),
      Bound("y_max", &SafetyZone::y_max),
  };
  return fields;
}

void ParseKeepOut(const KeyIn& k, const Env& env, Posture* posture) {
  const Context& ctx = k.ctx;
  const YAML::Node& keep = k.value;
  if (keep.IsScalar() && keep.Scalar() == "auto") {
    posture->keep_out_auto = true;
    posture->keep_out.clear();
    return;
  }
  if (!keep.IsMap()) {
    Fail(ctx, keep,
         "expected a map from robot name to points or auto for " + k.path + ", found " +
             Found(keep));
  }
  const std::vector<std::string>& robot_names = *env.robot_names;
  posture->keep_out_auto = false;
  posture->keep_out.clear();
  for (const auto& item : keep) {
    const std::string robot = ReadString(ctx, item.first, k.path);
    const auto it = std::find(robot_names.begin(), robot_names.end(), robot);
    if (it == robot_names.end()) {
      Fail(ctx, item.first,
           "expected a robot name (" + Join(robot_names) + ") in " + k.path + ", found '" + robot +
               "'");
    }
    const int r = static_cast<int>(it - robot_names.begin());
    if (r == env.robot) {
      Fail(ctx, item.first,
           "expected another robot in " + k.path + ", found the robot itself ('" + robot + "')");
    }
    if (posture->keep_out.count(r)) {
      Fail(ctx, item.first,
           "expected each robot once in " + k.path + ", found '" + robot + "' twice");
    }
    posture->keep_out[r] =
        ReadPointSet(ctx, item.second, env.scenario->grid, k.path + "." + robot, true);
  }
}

// A posture; the first entry, name, is not in a patch (a patch names the posture it changes).
const Fields<Posture>& PostureFields() {
  static const Fields<Posture> fields = {
      Custom<Posture>(
          "name", Need::kRequired,
          [](const KeyIn& k, Env& env, Posture* p) {
            p->name = ReadName(k.ctx, k.value, k.path);
            for (const Posture& other : *env.earlier_postures) {
              if (other.name == p->name) {
                Fail(k.ctx, k.value,
                     "expected a unique posture name in " + env.list_path + ", found '" + p->name +
                         "' twice");
              }
            }
          },
          [](YAML::Emitter& out, const Posture& p, const Scenario&) { out << p.name; }),
      Custom<Posture>(
          "face", Need::kOptional,
          [](const KeyIn& k, Env& env, Posture* p) {
            p->face = ReadPoint(k.ctx, k.value, env.scenario->grid, k.path);
          },
          [](YAML::Emitter& out, const Posture& p, const Scenario& s) {
            out << PointLabel(s.grid, p.face);
          })
          .When([](const Posture& p, const Scenario&) { return p.face >= 0; }),
      Custom<Posture>("keep_out", Need::kOptional, ParseKeepOut,
                      [](YAML::Emitter& out, const Posture& p, const Scenario& s) {
                        if (p.keep_out_auto) {
                          out << "auto";
                          return;
                        }
                        out << YAML::BeginMap;
                        for (const auto& [robot, points] : p.keep_out) {
                          out << YAML::Key << s.robots[robot].name << YAML::Value;
                          EmitPoints(out, s.grid, points);
                        }
                        out << YAML::EndMap;
                      })
          .When([](const Posture& p, const Scenario&) {
            return p.keep_out_auto || !p.keep_out.empty();
          }),
      Custom<Posture>(
          "q", Need::kOptional,
          [](const KeyIn& k, Env&, Posture* p) { p->q = ReadNumbers(k.ctx, k.value, k.path); },
          [](YAML::Emitter& out, const Posture& p, const Scenario&) {
            EmitNumbers(out, p.q.data(), p.q.size());
          })
          .When([](const Posture& p, const Scenario&) { return !p.q.empty(); }),
  };
  return fields;
}

std::vector<std::string> PostureNames(const Robot& robot) {
  std::vector<std::string> names;
  for (const Posture& p : robot.postures) names.push_back(p.name);
  return names;
}

// a file's list of postures, or a patch's {POSTURE: {face, keep_out, q}} naming postures of the
// robot
void ParsePostures(const KeyIn& k, Env& env, Robot* robot) {
  const Context& ctx = k.ctx;
  const YAML::Node& node = k.value;
  if (ctx.partial) {
    if (!node.IsMap()) {
      Fail(ctx, node, "expected " + k.path + ".POSTURE.KEY in an override, found " + Found(node));
    }
    for (const auto& item : node) {
      const std::string name = ReadString(ctx, item.first, k.path);
      const int p = FindPosture(*robot, name);
      if (p < 0) {
        Fail(ctx, item.first,
             "expected a posture of " + robot->name + " (" + Join(PostureNames(*robot)) + ") in " +
                 k.path + ", found '" + name + "'");
      }
      ReadMap(ctx, item.second, k.path + "." + name, PostureFields(), env,
              &robot->postures[static_cast<std::size_t>(p)], 1);
    }
    return;
  }
  if (!node.IsSequence() || node.size() == 0) {
    Fail(ctx, node,
         "expected a non-empty list of postures for " + k.path + ", found " + Found(node));
  }
  std::vector<Posture> postures;
  Env list_env = env;
  list_env.earlier_postures = &postures;
  list_env.list_path = k.path;
  for (std::size_t i = 0; i < node.size(); ++i) {
    Posture posture;
    ReadMap(ctx, node[i], k.path + "[" + std::to_string(i) + "]", PostureFields(), list_env,
            &posture);
    postures.push_back(std::move(posture));
  }
  robot->postures = std::move(postures);
}

// A robot's name, its MJCF file and where the physical cell places it (base, safety_zone).
Fields<Robot> PlacementFields() {
  return {
      ListName(&Robot::name),
      Member("model", Need::kOptional, &Robot::model, Path())
          .When([](const Robot& r, const Scenario&) { return !r.model.empty(); }),
      Custom<Robot>(
          "base", Need::kOptional,
          [](const KeyIn& k, Env& env, Robot* r) {
            CheckKeys(k.ctx, k.value, k.path, BaseFields());
            r->has_base = true;
            r->base_rpy = {0.0, 0.0, 0.0};
            ParseFields(k.ctx, k.value, k.path, k.path, BaseFields(), env, r);
          },
          [](YAML::Emitter& out, const Robot& r, const Scenario& s) {
            SaveFields(out, BaseFields(), r, s, true);
          })
          .When([](const Robot& r, const Scenario&) { return r.has_base; }),
      Custom<Robot>(
          "safety_zone", Need::kOptional,
          [](const KeyIn& k, Env& env, Robot* r) {
            SafetyZone zone;
            zone.enabled = true;
            ReadMap(k.ctx, k.value, k.path, SafetyZoneFields(), env, &zone);
            if (!(zone.x_min < zone.x_max) || !(zone.y_min < zone.y_max)) {
              Fail(k.ctx, k.value,
                   "expected x_min < x_max and y_min < y_max for " + k.path +
                       ", found an empty zone");
            }
            r->safety_zone = zone;
          },
          [](YAML::Emitter& out, const Robot& r, const Scenario& s) {
            SaveFields(out, SafetyZoneFields(), r.safety_zone, s, true);
          })
          .When([](const Robot& r, const Scenario&) { return r.safety_zone.enabled; }),
  };
}

// A robot's points and postures: home, reach, postures and the default posture.
Fields<Robot> MotionFields() {
  return {
      Custom<Robot>(
          "home", Need::kRequired,
          [](const KeyIn& k, Env& env, Robot* r) {
            r->home = ReadPoint(k.ctx, k.value, env.scenario->grid, k.path);
          },
          [](YAML::Emitter& out, const Robot& r, const Scenario& s) {
            out << PointLabel(s.grid, r.home);
          }),
      Custom<Robot>(
          "reach", Need::kRequired,
          [](const KeyIn& k, Env& env, Robot* r) {
            if (k.value.IsScalar() && k.value.Scalar() == "auto") {
              r->reach_auto = true;
              r->reach.clear();
            } else {
              r->reach_auto = false;
              r->reach = ReadPointSet(k.ctx, k.value, env.scenario->grid, k.path, false);
            }
          },
          [](YAML::Emitter& out, const Robot& r, const Scenario& s) {
            if (r.reach_auto) {
              out << "auto";
            } else {
              EmitPoints(out, s.grid, r.reach);
            }
          }),
      Custom<Robot>("postures", Need::kRequired, ParsePostures,
                    [](YAML::Emitter& out, const Robot& r, const Scenario& s) {
                      out << YAML::BeginSeq;
                      for (const Posture& p : r.postures) {
                        SaveFields(out, PostureFields(), p, s, true);
                      }
                      out << YAML::EndSeq;
                    }),
      Custom<Robot>(
          "posture", Need::kOptional,
          [](const KeyIn& k, Env&, Robot* r) {
            const std::string name = ReadString(k.ctx, k.value, k.path);
            r->posture = FindPosture(*r, name);
            if (r->posture < 0) {
              Fail(k.ctx, k.value,
                   "expected a posture of " + r->name + " (" + Join(PostureNames(*r)) + ") for " +
                       k.path + ", found '" + name + "'");
            }
          },
          [](YAML::Emitter& out, const Robot& r, const Scenario&) {
            out << r.postures[r.posture].name;
          }),
  };
}

// A robot, in the order that messages list its keys (its name first: ParseRobots reads it
// ahead).
const Fields<Robot>& RobotFields() {
  static const Fields<Robot> fields = Joined({PlacementFields(), MotionFields()});
  return fields;
}

void ParseRobot(const Context& ctx, const YAML::Node& node, const Scenario& s, int self,
                const std::vector<std::string>& robot_names, const std::string& path,
                Robot* robot) {
  Env env;
  env.scenario = &s;
  env.robot = self;
  env.robot_names = &robot_names;
  ReadMap(ctx, node, path, RobotFields(), env, robot);
  // the home point must be reachable: a robot rests there (checked against physics when auto)
  if (!robot->reach_auto && !Contains(robot->reach, robot->home)) {
    const YAML::Node home = node["home"];
    const YAML::Node reach = node["reach"];
    Fail(ctx, home.IsDefined() ? home : (reach.IsDefined() ? reach : node),
         "expected the home point of " + robot->name + " in its reach set, found " +
             s.grid.points[robot->home].name + " outside it");
  }
}

}  // namespace

void ParseRobots(const Context& ctx, const YAML::Node& node, Scenario* s) {
  if (ctx.partial) {
    // override: {ROBOT: {key: value}}
    if (!node.IsMap()) Fail(ctx, node, "expected robots.NAME.KEY, found " + Found(node));
    std::vector<std::string> names;
    for (const Robot& r : s->robots) names.push_back(r.name);
    for (const auto& item : node) {
      const std::string name = ReadString(ctx, item.first, "robots");
      const int r = FindRobot(*s, name);
      if (r < 0)
        Fail(ctx, item.first, "expected a robot name (" + Join(names) + "), found '" + name + "'");
      ParseRobot(ctx, item.second, *s, r, names, "robots." + name, &s->robots[r]);
    }
    return;
  }
  if (!node.IsSequence() || node.size() == 0) {
    Fail(ctx, node, "expected a non-empty list of robots, found " + Found(node));
  }
  // names first: postures refer to robots listed after them
  std::vector<std::string> names;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = "robots[" + std::to_string(i) + "]";
    if (!node[i].IsMap())
      Fail(ctx, node[i], "expected a map for " + path + ", found " + Found(node[i]));
    // the name entry of the robot's table, read ahead
    const Field<Robot>& name_field = RobotFields().front();
    const YAML::Node name = node[i][name_field.key];
    if (!name.IsDefined()) {
      Fail(ctx, node[i],
           "expected key '" + std::string(name_field.key) + "' in " + path + ", found none");
    }
    const std::string n = ReadName(ctx, name, path + "." + name_field.key);
    if (std::find(names.begin(), names.end(), n) != names.end()) {
      Fail(ctx, name, "expected a unique robot name, found '" + n + "' twice");
    }
    names.push_back(n);
  }
  s->robots.assign(node.size(), Robot{});
  for (std::size_t i = 0; i < node.size(); ++i) {
    ParseRobot(ctx, node[i], *s, static_cast<int>(i), names, "robots[" + std::to_string(i) + "]",
               &s->robots[i]);
  }
}

void SaveRobots(YAML::Emitter& out, const Scenario& s) {
  out << YAML::BeginSeq;
  for (const Robot& r : s.robots) SaveFields(out, RobotFields(), r, s, false);
  out << YAML::EndSeq;
}

}  // namespace ecaif::scenarios::internal
