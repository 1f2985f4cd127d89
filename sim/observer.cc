#include "sim/observer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ecaif::sim {
namespace {

void CheckArguments(const WorldSnapshot& snapshot, const std::vector<HandGridInfo>& hand_info,
                    const ObserverOptions& options, const std::mt19937_64* rng) {
  if (!(options.tolerance > 0.0)) {
    throw std::invalid_argument("Discretize: tolerance must be > 0, got " +
                                std::to_string(options.tolerance));
  }
  if (!hand_info.empty() && hand_info.size() != snapshot.hands.size()) {
    throw std::invalid_argument("Discretize: expected " + std::to_string(snapshot.hands.size()) +
                                " hand infos (one per hand) or none, got " +
                                std::to_string(hand_info.size()));
  }
  if (options.noise_std > 0.0 && rng == nullptr) {
    throw std::invalid_argument("Discretize: noise_std > 0 needs an RNG");
  }
}

// x-y of a position, with sensor noise when enabled
Eigen::Vector2d Sense(const Eigen::Vector3d& p_W, const ObserverOptions& options,
                      std::mt19937_64* rng) {
  Eigen::Vector2d xy(p_W.x(), p_W.y());
  if (options.noise_std > 0.0) {
    std::normal_distribution<double> noise(0.0, options.noise_std);
    xy.x() += noise(*rng);
    xy.y() += noise(*rng);
  }
  return xy;
}

bool AtRest(const Eigen::Vector3d& p_WT, const HandGridInfo& info, double tolerance) {
  for (const Eigen::Vector3d& rest : info.rest_positions) {
    if ((p_WT - rest).norm() <= tolerance) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::optional<int> NearestGridPoint(const std::vector<GridPoint>& grid, double x, double y,
                                    double tolerance) {
  std::optional<int> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < grid.size(); ++i) {
    const double distance = std::hypot(grid[i].xy[0] - x, grid[i].xy[1] - y);
    if (distance <= tolerance && distance < best_distance) {
      best = static_cast<int>(i);
      best_distance = distance;
    }
  }
  return best;
}

GridObservation Discretize(const WorldSnapshot& snapshot, const std::vector<GridPoint>& grid,
                           const std::vector<HandGridInfo>& hand_info,
                           const ObserverOptions& options, std::mt19937_64* rng) {
  CheckArguments(snapshot, hand_info, options, rng);
  GridObservation observation;
  // draw every noise sample first, in a fixed order, so that results do not depend on branches
  std::vector<Eigen::Vector2d> object_xy;
  for (const ObjectSnapshot& object : snapshot.objects) {
    object_xy.push_back(Sense(object.p_WO, options, rng));
  }
  std::vector<Eigen::Vector2d> hand_xy;
  for (const HandSnapshot& hand : snapshot.hands) {
    hand_xy.push_back(Sense(hand.p_WT, options, rng));
  }
  // each object: under its holder, on the grid, or none (between points, off the table)
  for (size_t o = 0; o < snapshot.objects.size(); ++o) {
    int holder = -1;
    for (size_t h = 0; h < snapshot.hands.size(); ++h) {
      if (snapshot.hands[h].held_object == static_cast<int>(o)) {
        holder = static_cast<int>(h);
        break;
      }
    }
    const bool fallen = snapshot.objects[o].p_WO.z() < options.table_z - options.fall_margin;
    bool off_centre = false;
    // (a held object, and the hand that holds it, are at the point the object was taken from:
    // a grasp of a displaced object holds it over where it lay, within the object radius)
    const double object_radius = std::max(options.tolerance, options.object_radius);
    if (holder >= 0) {
      observation.objects.push_back(
          NearestGridPoint(grid, hand_xy[holder].x(), hand_xy[holder].y(), object_radius));
    } else if (!fallen) {
      const std::optional<int> at =
          NearestGridPoint(grid, object_xy[o].x(), object_xy[o].y(), object_radius);
      observation.objects.push_back(at);
      if (at && options.centre_tolerance > 0.0) {
        const GridPoint& p = grid[static_cast<std::size_t>(*at)];
        off_centre = std::hypot(p.xy[0] - object_xy[o].x(), p.xy[1] - object_xy[o].y()) >
                     options.centre_tolerance;
      }
    } else {
      observation.objects.emplace_back(std::nullopt);
    }
    observation.objects_off_centre.push_back(off_centre);
  }
  // the hands
  for (size_t h = 0; h < snapshot.hands.size(); ++h) {
    const HandSnapshot& hand = snapshot.hands[h];
    if (hand.held_object < 0 && !hand_info.empty() &&
        AtRest(hand.p_WT, hand_info[h], options.rest_tolerance)) {
      observation.hands.emplace_back(hand_info[h].home);
      continue;
    }
    const double radius =
        hand.held_object >= 0 ? std::max(options.tolerance, options.object_radius)
                              : options.tolerance;
    observation.hands.push_back(NearestGridPoint(grid, hand_xy[h].x(), hand_xy[h].y(), radius));
  }
  return observation;
}

}  // namespace ecaif::sim
