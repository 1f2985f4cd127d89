#include "worlds/make_world.h"

#include <stdexcept>

#include "worlds/mujoco_world.h"
#include "worlds/symbolic_world.h"

namespace ecaif::worlds {
namespace {

// one backend: its name, what it can do, and how its world is made
struct Backend {
  std::string name;
  bool physical = false;
  bool renders = false;
  std::unique_ptr<scenarios::World> (*make)(const scenarios::Scenario& scenario) = nullptr;
};

const std::vector<Backend>& Backends() {
  static const std::vector<Backend> backends = {
      {"symbolic", false, false,
       [](const scenarios::Scenario& scenario) -> std::unique_ptr<scenarios::World> {
         return std::make_unique<SymbolicWorld>(scenario);
       }},
      {"mujoco", true, true,
       [](const scenarios::Scenario& scenario) -> std::unique_ptr<scenarios::World> {
         return std::make_unique<MujocoWorld>(scenario);
       }},
  };
  return backends;
}

const Backend* Find(const std::string& name) {
  for (const Backend& backend : Backends()) {
    if (backend.name == name) return &backend;
  }
  return nullptr;
}

}  // namespace

const std::vector<std::string>& BackendNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Backend& backend : Backends()) out.push_back(backend.name);
    return out;
  }();
  return names;
}

std::string NameList(const std::vector<std::string>& names, const std::string& quote) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += quote;
    out += names[i];
    out += quote;
  }
  return out;
}

bool IsBackend(const std::string& backend) { return Find(backend) != nullptr; }

bool BackendRenders(const std::string& backend) {
  const Backend* found = Find(backend);
  return found != nullptr && found->renders;
}

std::vector<std::string> RenderingBackends() {
  std::vector<std::string> names;
  for (const Backend& backend : Backends()) {
    if (backend.renders) names.push_back(backend.name);
  }
  return names;
}

bool BackendIsPhysical(const std::string& backend) {
  const Backend* found = Find(backend);
  return found != nullptr && found->physical;
}

std::unique_ptr<scenarios::World> MakeWorld(const std::string& backend,
                                            const scenarios::Scenario& scenario) {
  const Backend* found = Find(backend);
  if (found == nullptr) {
    throw std::invalid_argument("backend: expected " + NameList(BackendNames()) + ", found '" +
                                backend + "'");
  }
  return found->make(scenario);
}

}  // namespace ecaif::worlds
