#include "sim/collision.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace ecaif::sim {

namespace {

std::string NameOr(const mjModel& model, mjtObj type, int id, const char* what) {
  const char* name = mj_id2name(&model, type, id);
  if (name != nullptr && name[0] != '\0') return std::string("'") + name + "'";
  return std::string(what) + " " + std::to_string(id);
}

void CheckBody(const mjModel& model, int body) {
  if (body < 0 || body >= model.nbody) {
    throw std::invalid_argument("CollisionFilter: expected body ids in [0, " +
                                std::to_string(model.nbody) + "), got " + std::to_string(body));
  }
}

}  // namespace

std::optional<Collision> FindCollisionAfterKinematics(const mjModel& model, mjData& data,
                                                      const CollisionFilter& filter) {
  if (filter.tolerance < 0) {
    throw std::invalid_argument("CollisionFilter: expected tolerance >= 0, got " +
                                std::to_string(filter.tolerance));
  }
  // mark the checked bodies
  std::vector<char> checked(model.nbody, 0);
  for (int b : filter.checked_bodies) {
    CheckBody(model, b);
    checked[b] = 1;
  }
  for (const auto& [a, b] : filter.allowed_body_pairs) {
    CheckBody(model, a);
    CheckBody(model, b);
  }
  mj_collision(&model, &data);

  // the deepest counted contact
  std::optional<Collision> worst;
  for (int i = 0; i < data.ncon; ++i) {
    const mjContact& contact = data.contact[i];
    if (contact.dist >= -filter.tolerance) continue;
    const int b1 = model.geom_bodyid[contact.geom1];
    const int b2 = model.geom_bodyid[contact.geom2];
    if (!checked[b1] && !checked[b2]) continue;
    bool allowed = false;
    for (const auto& [a, b] : filter.allowed_body_pairs) {
      if ((a == b1 && b == b2) || (a == b2 && b == b1)) {
        allowed = true;
        break;
      }
    }
    if (allowed) continue;
    if (!worst || -contact.dist > worst->depth) {
      worst = Collision{contact.geom1, contact.geom2, -contact.dist};
    }
  }
  return worst;
}

std::optional<Collision> FindCollision(const mjModel& model, mjData& data,
                                       const CollisionFilter& filter) {
  mj_kinematics(&model, &data);
  return FindCollisionAfterKinematics(model, data, filter);
}

std::string DescribeCollision(const mjModel& model, const Collision& collision) {
  char depth[32];
  std::snprintf(depth, sizeof(depth), "%.1f mm", 1000.0 * collision.depth);
  auto side = [&](int geom) {
    return "geom " + NameOr(model, mjOBJ_GEOM, geom, "#") + " (body " +
           NameOr(model, mjOBJ_BODY, model.geom_bodyid[geom], "#") + ")";
  };
  return side(collision.geom1) + " x " + side(collision.geom2) + ", depth " + depth;
}

}  // namespace ecaif::sim
