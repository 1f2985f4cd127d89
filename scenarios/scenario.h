#pragma once

// The scenario: every fact of a cell and its test cases, read from a YAML file
// (docs/scenarios.md documents the format). A plain struct filled by LoadScenario from defaults,
// then the file, then command-line overrides, and written back by SaveScenario into every run's
// output (Drake examples/hardware_sim/scenario.h).
//
// Grid points, robots, postures and cases are referred to by index everywhere after loading:
// a point index is its position in Grid::points (the `where` index of the models), a robot
// index its position in Scenario::robots (the action order), a posture index its position in
// Robot::postures. The settings sections' structs (agent, unmodelled, faults, observer) are in
// scenarios/scenario_settings.h, which this file includes.

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/grid_point.h"
#include "scenarios/scenario_settings.h"

namespace ecaif::scenarios {

// Thrown for every problem with a scenario file or override. what() is
// "FILE:LINE:COLUMN: what was expected, what was found" (line and column 1-based); for an
// override the FILE part is `override "KEY=VALUE"`.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The value of the `format` key every scenario file must carry.
inline constexpr std::string_view kScenarioFormat = "ecaif-scenario/1";

// One `where` of the grid (the one grid-point type of every layer, common/grid_point.h).
using GridPoint = common::GridPoint;

// The table of the physical cell (the MuJoCo world assembles it; sim/cell.h).
struct Table {
  // False when the file gives no `grid.table`: the table then covers every grid point and robot
  // base with 0.15 m to spare (sim::TableAround).
  bool explicit_size = false;
  // Centre of the table top (x, y) and its extent in x and y, world frame, metres (> 0).
  std::array<double, 2> center{0.0, 0.0};
  std::array<double, 2> size{1.0, 1.0};
  // Thickness, metres (> 0); the top is at Grid::table_z.
  double thickness = 0.04;
};

// The observable space cut into points.
struct Grid {
  // Height of the table top in the world frame, metres.
  double table_z = 0.0;
  // The table under the grid (physical world only).
  Table table;
  // A position within this x-y distance of a point (metres, > 0) is at that point.
  double tolerance = 0.03;
  // Physical world only: an object resting farther than `tolerance` from every point but within
  // this x-y distance (metres) of its nearest point is observed at that point, and a grasp there
  // aims at where it lies; farther from every point (or off the table) it is lost, which ends
  // the episode (docs/method.md, "Faults and recovery"). 0 (the default) means `tolerance`.
  double recovery_radius = 0.0;
  // The recovery radius in effect: recovery_radius, or tolerance when it is 0 or smaller.
  double ObjectRadius() const { return recovery_radius > tolerance ? recovery_radius : tolerance; }
  // The points in grid order; at least one.
  std::vector<GridPoint> points;
};

// Bounds on the x-y position of a robot's tool, world frame, metres, as real cells configure
// safety zones (they can keep points the arm could touch out of its reach set). Each bound is
// optional: an absent one is -inf (min) or +inf (max). Used only by the physical world.
struct SafetyZone {
  // False when the file gives no safety_zone.
  bool enabled = false;
  double x_min = -std::numeric_limits<double>::infinity();
  double x_max = std::numeric_limits<double>::infinity();
  double y_min = -std::numeric_limits<double>::infinity();
  double y_max = std::numeric_limits<double>::infinity();
};

// A rest posture of a robot. Postures change only by scenario events.
struct Posture {
  // Unique among the robot's postures.
  std::string name;
  // Grid index of the point the posture faces, or -1 when none.
  int face = -1;
  // keep_out[r]: the grid indices (sorted, grid order) that this posture makes unreachable for
  // robot r (docs/semantics.md, rule 2). Robots without an entry are not affected. Never
  // contains the robot's own index.
  std::map<int, std::vector<int>> keep_out;
  // True when the file says `keep_out: auto`: keep_out is empty until it is filled from physics
  // (worlds/reach.h, FillReachFromPhysics).
  bool keep_out_auto = false;
  // Optional joint configuration of the posture for the physical world, radians, one entry per
  // arm joint (base to tool); empty when the file gives none.
  std::vector<double> q;
};

// A controlled `what`.
struct Robot {
  // Unique among robots; no spaces, commas or parentheses.
  std::string name;
  // MJCF file of the robot, as an absolute path (resolved against the scenario file's folder);
  // empty when none. Required by the physical world, which places it at `base` with its names
  // prefixed by the lowercased robot name and "_" (docs/models.md).
  std::string model;
  // Base pose of the robot in the world frame for the physical world: position (metres) and
  // roll-pitch-yaw (radians, the MJCF euler="xyz" convention). has_base is false when the file
  // gives none (the physical world then refuses the scenario).
  bool has_base = false;
  std::array<double, 3> base_xyz{0.0, 0.0, 0.0};
  std::array<double, 3> base_rpy{0.0, 0.0, 0.0};
  // Optional safety zone for the physical world.
  SafetyZone safety_zone;
  // Grid index of the hand's rest point; an element of reach.
  int home = 0;
  // Grid indices the hand can reach, sorted in grid order, non-empty, no duplicates.
  std::vector<int> reach;
  // True when the file says `reach: auto`: reach is empty until it is filled from physics
  // (worlds/reach.h, FillReachFromPhysics), and the home is checked then.
  bool reach_auto = false;
  // At least one posture.
  std::vector<Posture> postures;
  // Index of the default posture in postures (cases may override it).
  int posture = 0;
};

// A non-controlled `what`.
struct Object {
  // Unique among objects and robots; a name as above.
  std::string name;
  // Grid index where the object starts every episode (a case may name another: Case::starts).
  int start = 0;
  // Physical world only: edge lengths of the object's box (metres, each in (0, 1]), its mass
  // (kg, > 0) and colour (RGBA, each in [0, 1]). The defaults are the paper's 20 mm, 30 g red
  // cube.
  std::array<double, 3> size{0.02, 0.02, 0.02};
  double mass = 0.03;
  std::array<double, 4> rgba{0.85, 0.12, 0.10, 1.0};
};

// What a scenario event does.
enum class EventKind {
  kSetTarget,   // the preference of object `object` moves to `point`
  kSetPosture,  // robot `robot` takes posture `posture`
};

// Case::targets and Event::object: an object the case sets no target for.
inline constexpr int kNoTarget = -1;

// A timed change during an episode.
struct Event {
  // The event fires before the decisions of timestep `at`; 1 <= at <= T - 1.
  int at = 1;
  // What the event does; the fields below that it does not use are -1.
  EventKind kind = EventKind::kSetTarget;
  // kSetTarget: grid index of the new target of object `object` (an object index); else -1.
  int point = -1;
  int object = -1;
  // kSetPosture: robot index and posture index; else -1.
  int robot = -1;
  int posture = -1;
};

// One test case of the scenario.
struct Case {
  // Unique among cases, e.g. "S1b".
  std::string name;
  // Free text, may be empty.
  std::string description;
  // Initial target per object (one entry per object, in object order): a grid index, the
  // preference C over that object's `where`, or kNoTarget for an object the case leaves alone
  // (`target: P5` gives the first object's, `targets: {object: P5, box2: P12}` any). At least
  // one object has a target; the targets are distinct (two objects cannot rest on one point).
  std::vector<int> targets;
  // Start point per object (one entry per object, in object order): the object's `start`
  // unless the case names another (`starts: {object: P6}`).
  std::vector<int> starts;
  // Initial posture index per robot (one entry per robot, in robot order): the robot's default
  // unless the case names another.
  std::vector<int> postures;
  // Events in the order they are listed (several may share a timestep: they fire in order).
  std::vector<Event> events;
  // Number of timesteps, >= 1: the episode runs tau = 0 .. T-1 at most.
  int T = 12;
  // Success: every object with a target rests within this x-y distance (metres, > 0) of its
  // target point, released. The symbolic world, which has no positions, ignores it.
  double success_tolerance = 0.02;
};

// A resolved scenario.
struct Scenario {
  // Always kScenarioFormat after loading.
  std::string format{kScenarioFormat};
  // The scenario's name (a name: no spaces, commas, dots, quotes, '=' or parentheses).
  std::string name;
  // Free text; may be empty.
  std::string description;
  // Absolute path of the scenario file it was loaded from (empty for a struct built in code).
  std::string source;
  // Optional MJCF scene, as an absolute path (resolved against the scenario file's folder).
  std::string scene;
  // The observable space.
  Grid grid;
  // The controlled whats, in action order; at least one.
  std::vector<Robot> robots;
  // The non-controlled whats; at least one.
  std::vector<Object> objects;
  // At least one case.
  std::vector<Case> cases;
  // Settings shared by every controller.
  AgentSettings agent;
  // Injected faults (the file's `faults` section); all off by default.
  FaultSettings faults;
  // What the world does and the models are not told (the file's `unmodelled` section).
  UnmodelledFacts unmodelled;
  // How the MuJoCo world observes the objects (the file's `observer` section).
  ObserverSettings observer;
  // Grid indices, sorted, of the points that the rules block for every robot because an
  // obstacle stands there (rule 2). Empty in a scenario as loaded: only TrueScenario sets it,
  // from unmodelled.obstacles, so that the models built from a loaded scenario know of none.
  std::vector<int> obstacles;
  // Seed of the first episode (a run with N seeds uses seed .. seed + N - 1).
  std::uint64_t seed = 0;
};

// Loads the scenario at `path`: the defaults of the structs above, then the file, then each
// override in order. An override is "KEY=VALUE" where KEY is a dotted path (`seed`,
// `agent.policy_len`, `grid.tolerance`, `robots.COBOTTA.posture`, `cases.S1b.T`; list elements
// are selected by name) and VALUE is YAML (`3`, `P5`, `[P1, UO]`). Throws ScenarioError on any
// problem: unreadable file, YAML syntax, unknown or duplicate key, missing key, wrong type,
// NaN or infinite number, value out of range, unknown or duplicate point/robot/posture/case
// name, empty reach set, home outside the reach set, an event outside 1..T-1, a keep-out on
// the robot itself.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Parses a scenario from YAML text; `label` names it in error messages and relative paths are
// resolved against `base_dir`. Otherwise as LoadScenario.
Scenario ParseScenario(const std::string& yaml, const std::string& label,
                       const std::string& base_dir, const std::vector<std::string>& overrides = {});

// Returns the resolved scenario as YAML text in the file format (every default written out,
// paths absolute; the `faults` section only when some fault is on and the `observer` section only
// when it is not the default, so that a run without them writes what it wrote before they
// existed); ParseScenario of it gives back an equal scenario.
std::string SaveScenario(const Scenario& scenario);

// Returns the grid index of the point whose name or alias is `name`, or -1 when there is none.
int FindPoint(const Grid& grid, std::string_view name);

// Returns the label output uses for a point: its alias when it has one (UO, Int, CO), else its
// name. Precondition: 0 <= index < grid.points.size().
const std::string& PointLabel(const Grid& grid, int index);

// Returns the index of the robot named `name`, or -1.
int FindRobot(const Scenario& scenario, std::string_view name);

// Returns the index of the object named `name`, or -1.
int FindObject(const Scenario& scenario, std::string_view name);

// Returns whether the faults of `scenario` can leave an object off-centre at a point: grasp
// slips (faults.grasp_slip.probability > 0), or disturbances that push the object
// (faults.disturbance.probability and object_push > 0). Observation faults move nothing.
bool FaultsDisplaceObjects(const Scenario& scenario);

// Returns whether the models of `scenario` carry displaced-object values: agent.displaced_objects
// true, or auto (the default) and FaultsDisplaceObjects.
bool ModelsDisplacedObjects(const Scenario& scenario);

// Returns the planners' cut (core::PlannerOptions::prune_mass) for `scenario`: agent.prune_mass
// as the file gives it, or with agent.prune_mass auto (the default) the sum of
// core::AutoPruneMass of the planner (1e-3 for si, 0 for the others) and, when the models have
// displaced-object values (ModelsDisplacedObjects), agent.drop_probability +
// agent.displacement_probability (the sum at most 0.5).
double PlannerPruneMass(const Scenario& scenario);

// Returns the scenario as the world plays it: `scenario` with its unmodelled facts made facts
// of the rules, i.e. obstacles = unmodelled.obstacles and every robot's reach without its
// unmodelled.unreachable points (unmodelled itself is kept, for the physical world's
// obstacles). Equal to `scenario` when unmodelled is empty; applying it twice changes nothing
// more. The symbolic and MuJoCo worlds and the optimal agent use it; the model builders never.
// Taken by value: a caller that keeps only the result moves its scenario in.
Scenario TrueScenario(Scenario scenario);

// Returns the targets of case `c` after all of its set_target events (one entry per object,
// kNoTarget where none): what an episode that runs to T ends with.
std::vector<int> FinalTargets(const Case& c);

// Returns the index of the posture of `robot` named `name`, or -1.
int FindPosture(const Robot& robot, std::string_view name);

// Returns the case named `name`; throws ScenarioError (listing the case names) when there is
// none.
const Case& FindCase(const Scenario& scenario, std::string_view name);

// Returns true when the sorted grid-index list `points` contains `point`.
bool Contains(const std::vector<int>& points, int point);

}  // namespace ecaif::scenarios
