// The settings sections of the scenario format as field tables (scenario_fields.h): faults
// (grasp slip, observation faults, planner limit, disturbance), unmodelled (what the world does
// and the models are not told) and observer (how the MuJoCo world observes the objects). The
// agent section is in scenario_agent.cc.

#include <algorithm>
#include <string>
#include <vector>

#include "scenarios/scenario_fields.h"

namespace ecaif::scenarios::internal {
namespace {

// --- unmodelled -------------------------------------------------------------

const Fields<UnmodelledFacts>& UnmodelledFields() {
  using U = UnmodelledFacts;
  static const Fields<U> fields = {
      Custom<U>(
          "obstacles", Need::kOptional,
          [](const KeyIn& k, Env& env, U* u) {
            u->obstacles = ReadPointSet(k.ctx, k.value, env.scenario->grid, k.path, true);
          },
          [](YAML::Emitter& out, const U& u, const Scenario& s) {
            EmitPoints(out, s.grid, u.obstacles);
          })
          .Compared([](const U& a, const U& b) { return a.obstacles == b.obstacles; }),
      Member("obstacle_size", Need::kOptional, &U::obstacle_size, EdgeLengths())
          .When([](const U& u, const Scenario&) { return !u.obstacles.empty(); }),
      // a map from robot name to the points of its declared reach that it cannot really reach
      Custom<U>(
          "unreachable", Need::kOptional,
          [](const KeyIn& k, Env& env, U* u) {
            const Scenario& s = *env.scenario;
            if (!k.value.IsMap()) {
              Fail(k.ctx, k.value,
                   "expected a map from robot names to lists of grid points for " + k.path +
                       ", found " + Found(k.value));
            }
            // (an override names some robots: the others keep theirs)
            if (u->unreachable.size() != s.robots.size())
              u->unreachable.assign(s.robots.size(), {});
            std::vector<int> seen;
            for (const auto& item : k.value) {
              const std::string name = ReadString(k.ctx, item.first, k.path);
              const int r = FindRobot(s, name);
              if (r < 0) {
                std::vector<std::string> names;
                for (const Robot& robot : s.robots) names.push_back(robot.name);
                Fail(k.ctx, item.first,
                     "expected a robot name (" + Join(names) + ") in " + k.path + ", found '" +
                         name + "'");
              }
              if (std::find(seen.begin(), seen.end(), r) != seen.end()) {
                Fail(k.ctx, item.first,
                     "expected each robot once in " + k.path + ", found '" + name + "' twice");
              }
              seen.push_back(r);
              u->unreachable[static_cast<std::size_t>(r)] =
                  ReadPointSet(k.ctx, item.second, s.grid, k.path + "." + name, true);
            }
          },
          [](YAML::Emitter& out, const U& u, const Scenario& s) {
            out << YAML::BeginMap;
            for (std::size_t r = 0; r < u.unreachable.size(); ++r) {
              if (u.unreachable[r].empty()) continue;
              out << YAML::Key << s.robots[r].name << YAML::Value;
              EmitPoints(out, s.grid, u.unreachable[r]);
            }
            out << YAML::EndMap;
          })
          .When([](const U& u, const Scenario&) {
            return std::any_of(u.unreachable.begin(), u.unreachable.end(),
                               [](const std::vector<int>& points) { return !points.empty(); });
          })
          .Compared([](const U& a, const U& b) { return a.unreachable == b.unreachable; }),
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

// --- observer ---------------------------------------------------------------

const Fields<ObserverCamera>& CameraFields() {
  using C = ObserverCamera;
  static const Fields<C> fields = {
      Member("name", Need::kRequired, &C::name, Name()),
      // position and look_at place a new camera (ParseCameras checks that both or neither come)
      Custom<C>(
          "position", Need::kOptional,
          [](const KeyIn& k, Env&, C* c) {
            c->position = ReadFixed<3>(k.ctx, k.value, k.path);
            c->placed = true;
          },
          [](YAML::Emitter& out, const C& c, const Scenario&) {
            EmitNumbers(out, c.position.data(), 3);
          })
          .When([](const C& c, const Scenario&) { return c.placed; })
          .Compared([](const C& a, const C& b) {
            return a.placed == b.placed && a.position == b.position;
          }),
      Member("look_at", Need::kOptional, &C::look_at, Numbers<3>())
          .When([](const C& c, const Scenario&) { return c.placed; }),
      Member("fovy", Need::kOptional, &C::fovy, RealIn(0.0, true, 180.0, true))
          .When([](const C& c, const Scenario&) { return c.placed; }),
      Member("width", Need::kOptional, &C::width, Integer(16, 4096)),
      Member("height", Need::kOptional, &C::height, Integer(16, 4096)),
  };
  return fields;
}

// a list of cameras (an override's list replaces the file's)
std::vector<ObserverCamera> ParseCameras(const Context& file_ctx, const YAML::Node& node,
                                         const std::string& path) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(file_ctx, node,
         "expected a non-empty list of cameras for " + path + ", found " + Found(node));
  }
  Context ctx = file_ctx;
  ctx.partial = false;
  std::vector<ObserverCamera> cameras(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item = path + "[" + std::to_string(i) + "]";
    Env env;
    ReadMap(ctx, node[i], item, CameraFields(), env, &cameras[i]);
    const ObserverCamera& c = cameras[i];
    if (node[i]["position"].IsDefined() != node[i]["look_at"].IsDefined()) {
      Fail(ctx, node[i],
           "expected both position and look_at in " + item +
               " (a camera placed in the cell) or "
               "neither (a camera the cell has), found one");
    }
    if (!c.placed && node[i]["fovy"].IsDefined()) {
      Fail(ctx, node[i]["fovy"],
           "expected fovy in " + item +
               " only with position and look_at (a camera of the cell "
               "keeps its own), found it alone");
    }
    if (c.placed && c.position == c.look_at) {
      Fail(ctx, node[i]["look_at"],
           "expected " + item + ".look_at to differ from its position, found the same point");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (cameras[j].name == c.name) {
        Fail(ctx, node[i]["name"],
             "expected camera names unique in " + path + ", found '" + c.name + "' again");
      }
    }
  }
  return cameras;
}

bool SameCameras(const std::vector<ObserverCamera>& a, const std::vector<ObserverCamera>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!Same(CameraFields(), a[i], b[i])) return false;
  }
  return true;
}

const Fields<ObserverSettings>& ObserverFields() {
  using O = ObserverSettings;
  static const Fields<O> fields = {
      Custom<O>(
          "kind", Need::kOptional,
          [](const KeyIn& k, Env&, O* o) {
            const std::string kind = ReadString(k.ctx, k.value, k.path);
            if (kind == "ground_truth") {
              o->kind = ObserverKind::kGroundTruth;
            } else if (kind == "camera") {
              o->kind = ObserverKind::kCamera;
            } else {
              Fail(k.ctx, k.value,
                   "expected ground_truth or camera for " + k.path + ", found '" + kind + "'");
            }
          },
          [](YAML::Emitter& out, const O& o, const Scenario&) {
            out << (o.kind == ObserverKind::kCamera ? "camera" : "ground_truth");
          })
          .Compared([](const O& a, const O& b) { return a.kind == b.kind; }),
      // the cell's cameras (the default) are not written
      Custom<O>(
          "cameras", Need::kOptional,
          [](const KeyIn& k, Env&, O* o) { o->cameras = ParseCameras(k.ctx, k.value, k.path); },
          [](YAML::Emitter& out, const O& o, const Scenario& s) {
            out << YAML::BeginSeq;
            for (const ObserverCamera& c : o.cameras) SaveFields(out, CameraFields(), c, s, true);
            out << YAML::EndSeq;
          })
          .When([](const O& o, const Scenario&) { return !o.cameras.empty(); })
          .Compared([](const O& a, const O& b) { return SameCameras(a.cameras, b.cameras); }),
      Member("hue_tolerance", Need::kOptional, &O::hue_tolerance, RealIn(0.0, true, 180.0, false)),
      Member("min_pixels", Need::kOptional, &O::min_pixels, Integer(1, 1 << 24)),
  };
  return fields;
}

}  // namespace

void ParseObserver(const Context& ctx, const YAML::Node& node, ObserverSettings* observer) {
  Env env;
  ReadMap(ctx, node, "observer", ObserverFields(), env, observer);
}

void SaveObserver(YAML::Emitter& out, const Scenario& s) {
  SaveFields(out, ObserverFields(), s.observer, s, false);
}

bool DefaultObserver(const ObserverSettings& o) {
  return Same(ObserverFields(), o, ObserverSettings{});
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

void ParseUnmodelled(const Context& ctx, const YAML::Node& node, const Scenario& s,
                     UnmodelledFacts* unmodelled) {
  Env env;
  env.scenario = &s;
  ReadMap(ctx, node, "unmodelled", UnmodelledFields(), env, unmodelled);
}

void SaveUnmodelled(YAML::Emitter& out, const Scenario& s) {
  SaveFields(out, UnmodelledFields(), s.unmodelled, s, false);
}

}  // namespace ecaif::scenarios::internal
