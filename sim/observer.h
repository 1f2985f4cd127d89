#pragma once

#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/grid_point.h"
#include "sim/simulation.h"

namespace ecaif::sim {

// A named grid point on the table, world frame W, m. The grid is scenario data handed in by the
// caller; sim never reads it from files.
using GridPoint = common::GridPoint;

// How a hand's observation is resolved, per hand of the snapshot (same order).
struct HandGridInfo {
  // Grid index of the robot's home point (its hand's `where` while it rests).
  int home = -1;
  // Tool-site positions (W, m) of the robot's rest postures; a hand that is not holding an
  // object and lies within ObserverOptions::rest_tolerance of one of them is at `home`, even if
  // the posture holds it above another point (COBOTTA resting toward P14).
  std::vector<Eigen::Vector3d> rest_positions;
};

// Parameters of Discretize.
struct ObserverOptions {
  // A position within this x-y distance (m) of a point is at that point; farther from every
  // point it is off the grid. Must be > 0.
  double tolerance = 0.03;
  // An object (not held) within this x-y distance (m) of its nearest point is at that point, so
  // that one a fault left between points is seen where a grasp can still reach it; values below
  // `tolerance` (the default 0) mean `tolerance`.
  double object_radius = 0.0;
  // An object (not held) farther than this x-y distance (m) from the point it is observed at is
  // reported off-centre there (GridObservation::objects_off_centre); 0 (the default) reports
  // none.
  double centre_tolerance = 0.0;
  // Height of the table top in W, m.
  double table_z = 0.0;
  // An object lower than table_z - fall_margin (m) has fallen off the table: off the grid.
  double fall_margin = 0.05;
  // Distance (m, 3-D) within which a hand is at one of its rest positions.
  double rest_tolerance = 0.03;
  // Standard deviation (m) of Gaussian noise added to each observed x and y; 0 disables noise.
  // Noise needs an RNG passed to Discretize.
  double noise_std = 0.0;
};

// Grid indices observed in one snapshot; nullopt is a missing observation (off the grid).
struct GridObservation {
  // Where each object is, in snapshot order; a held object is at the point under the holding
  // hand.
  std::vector<std::optional<int>> objects;
  // Whether each object, not held and observed at a point, lies farther than
  // ObserverOptions::centre_tolerance from it; in snapshot order.
  std::vector<bool> objects_off_centre;
  // Where each hand is, in snapshot order.
  std::vector<std::optional<int>> hands;
};

// Index of the grid point nearest to (x, y) within `tolerance` (m, x-y distance), or nullopt
// when every point is farther (or the grid is empty). Ties go to the first point.
std::optional<int> NearestGridPoint(const std::vector<GridPoint>& grid, double x, double y,
                                    double tolerance);

// Maps a snapshot to grid indices: each object to the nearest point within object_radius (or the
// point under the hand that holds it, within object_radius too; none when it fell off the
// table), each hand to the point
// under it when it holds an object, to its home when it is at a rest position, else to the
// nearest point within tolerance. `hand_info` is empty or has one entry per snapshot hand. With
// options.noise_std > 0 the x-y positions are perturbed with draws from `rng` (which must then
// be non-null) in a fixed order: the objects, then the hands.
// Throws std::invalid_argument on a hand_info size mismatch, a non-positive tolerance, or noise
// without an RNG.
GridObservation Discretize(const WorldSnapshot& snapshot, const std::vector<GridPoint>& grid,
                           const std::vector<HandGridInfo>& hand_info,
                           const ObserverOptions& options, std::mt19937_64* rng = nullptr);

}  // namespace ecaif::sim
