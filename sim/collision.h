#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <mujoco/mujoco.h>

namespace ecaif::sim {

// Which contacts of a scene count as collisions in a planning or IK check. Contacts between two
// bodies that are both outside `checked_bodies` (the object resting on the table, another robot's
// base on the floor) never count: only the moving bodies are being checked.
struct CollisionFilter {
  // Body ids whose contacts are checked (the arm's bodies, a carried object). A contact counts
  // only if at least one of its two geoms belongs to one of these bodies.
  std::vector<int> checked_bodies;
  // Unordered pairs of body ids whose contacts are expected and ignored, e.g. the gripper pads
  // with the object at a grasp pose, or a carried object with the pads holding it.
  std::vector<std::pair<int, int>> allowed_body_pairs;
  // Penetration depth, m, below which a contact is not a collision (a contact with
  // mjContact::dist >= -tolerance is ignored). Must be >= 0.
  double tolerance = 1e-4;
};

// One contact that violates a CollisionFilter.
struct Collision {
  // The two MuJoCo geom ids in contact.
  int geom1 = -1;
  int geom2 = -1;
  // Penetration depth, m (positive when the geoms overlap).
  double depth = 0.0;
};

// Runs mj_kinematics and mj_collision on `data` (whose qpos the caller has set) and returns the
// deepest contact that the filter counts, or nothing when the configuration is collision-free.
// Only data's kinematic and contact fields are written. Throws std::invalid_argument when a body
// id is out of range or the tolerance is negative.
std::optional<Collision> FindCollision(const mjModel& model, mjData& data,
                                       const CollisionFilter& filter);

// As FindCollision, but without running mj_kinematics first: for callers that updated the
// kinematics themselves (e.g. after attaching a carried object).
std::optional<Collision> FindCollisionAfterKinematics(const mjModel& model, mjData& data,
                                                      const CollisionFilter& filter);

// Human-readable description of a collision: "geom 'a' (body 'A') x geom 'b' (body 'B'),
// depth 3.1 mm"; unnamed geoms and bodies are written by id.
std::string DescribeCollision(const mjModel& model, const Collision& collision);

}  // namespace ecaif::sim
