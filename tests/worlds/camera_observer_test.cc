// The camera observer (sim/camera_observer.h) on renders of the assembled cells: its cameras
// where the cell puts them, every object seen at every grid point, the figure of docs/models.md,
// one image per state, and what no camera sees. Its pure parts (the camera model, the colour
// segmentation) are in camera_image_test.cc.
#include "sim/camera_observer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/scenario.h"
#include "sim/cell.h"
#include "sim/observer.h"
#include "sim/render.h"
#include "sim/simulation.h"
#include "tests/sim/mujoco_fixture.h"
#include "tests/worlds/paper_cell.h"
#include "worlds/mujoco_cell.h"

namespace ecaif::sim {
namespace {

// the colour of the paper's cube, and a blue that no object of the paper's cell has
const std::array<double, 3> kRed{0.85, 0.12, 0.10};
const std::array<double, 3> kBlue{0.10, 0.30, 0.85};

// --- on renders of the assembled cell --------------------------------------------------------

using CameraObserverTest = MujocoTest;

// the cell's two cameras, as the model places them, at width x height (the scenario's default
// 640 x 480 unless given)
std::vector<CameraModel> CellCameras(const Simulation& simulation, int width = 640,
                                     int height = 480) {
  return {CameraFromModel(simulation.model(), simulation.data(), "overhead", width, height),
          CameraFromModel(simulation.model(), simulation.data(), "front", width, height)};
}

CameraObserver MakeObserver(const PaperCell& paper, std::vector<CameraModel> cameras) {
  std::vector<std::array<double, 3>> rgb;
  std::vector<double> half_heights;
  for (const scenarios::Object& object : paper.scenario.objects) {
    rgb.push_back({object.rgba[0], object.rgba[1], object.rgba[2]});
    half_heights.push_back(0.5 * object.size[2]);
  }
  return CameraObserver(paper.cell.simulation->model(), std::move(cameras), rgb, half_heights);
}

// puts object o at rest (upright, unturned) on the table at x-y, kinematics run
void PlaceObject(PaperCell* paper, int o, const Eigen::Vector2d& xy) {
  SimState state = paper->simulation().SaveState();
  mjtNum* qpos = state.qpos.data() + paper->cell.object_qpos[static_cast<std::size_t>(o)];
  qpos[0] = xy.x();
  qpos[1] = xy.y();
  qpos[2] = paper->scenario.grid.table_z + 0.5 * paper->scenario.objects[o].size[2];
  qpos[3] = 1.0;
  qpos[4] = qpos[5] = qpos[6] = 0.0;
  paper->simulation().RestoreState(state);
}

ObserverOptions OptionsOf(const scenarios::Scenario& scenario) {
  ObserverOptions options;
  options.tolerance = scenario.grid.tolerance;
  options.object_radius = scenario.grid.ObjectRadius();
  options.table_z = scenario.grid.table_z;
  return options;
}

TEST_F(CameraObserverTest, CamerasOfTheModelAreWhereTheCellPutsThem) {
  PaperCell paper = LoadPaperCell();
  const Simulation& simulation = paper.simulation();
  const CameraModel overhead =
      CameraFromModel(simulation.model(), simulation.data(), "overhead", 640, 480);
  EXPECT_TRUE(overhead.R_WC.isApprox(Eigen::Matrix3d::Identity(), 1e-9));
  EXPECT_DOUBLE_EQ(overhead.fovy, 45.0);
  EXPECT_THROW(CameraFromModel(simulation.model(), simulation.data(), "nope", 640, 480), SimError);
  EXPECT_THROW(CameraFromModel(simulation.model(), simulation.data(), "front", 0, 480),
               std::invalid_argument);

  // a placed camera compiles to the pose LookAtRotation gives
  CellSpec spec = worlds::CellSpecOf(paper.scenario);
  spec.cameras.push_back({"side", {0.9, 0.1, 0.8}, {-0.1, 0.05, 0.0}, 40.0});
  const MjModelPtr model = LoadCellModel(spec);
  const MjDataPtr data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  const CameraModel side = CameraFromModel(*model, *data, "side", 320, 240);
  EXPECT_TRUE(side.p_WC.isApprox(Eigen::Vector3d(0.9, 0.1, 0.8), 1e-9));
  EXPECT_TRUE(side.R_WC.isApprox(LookAtRotation({0.9, 0.1, 0.8}, {-0.1, 0.05, 0.0}), 1e-6))
      << side.R_WC;
  EXPECT_DOUBLE_EQ(side.fovy, 40.0);
  // names must be new, the pose proper
  spec.cameras.push_back({"overhead", {0, 0, 1}, {0, 0, 0}, 45.0});
  EXPECT_THROW(AssembleCellXml(spec), SimError);
  spec.cameras.back() = {"still", {0, 0, 1}, {0, 0, 1}, 45.0};
  EXPECT_THROW(AssembleCellXml(spec), SimError);
  spec.cameras.back() = {"wide", {0, 0, 1}, {0, 0, 0}, 180.0};
  EXPECT_THROW(AssembleCellXml(spec), SimError);
}

TEST_F(CameraObserverTest, SegmentationFindsTheCubeWhereItProjects) {
  PaperCell paper = LoadPaperCell();
  CameraObserver observer = MakeObserver(paper, CellCameras(paper.simulation(), 640, 480));
  const WorldSnapshot snapshot = paper.simulation().Observe();
  const Eigen::Vector3d centre = snapshot.objects[0].p_WO;
  for (int c = 0; c < 2; ++c) {
    const CameraModel& camera = observer.cameras()[static_cast<std::size_t>(c)];
    const Image image = observer.Render(paper.simulation().data(), c);
    if (const char* out = std::getenv("ECAIF_CAMERA_OUT")) {
      WritePng(std::string(out) + "_" + camera.name + ".png", image);
    }
    const std::optional<ColourBlob> blob = FindColourBlob(image, kRed, ColourSegmentation());
    ASSERT_TRUE(blob) << camera.name;
    const Eigen::Vector2d expected = *ProjectToPixel(camera, centre);
    // the silhouette of a 20 mm cube is 6 to 10 pixels across: its centroid lies within 1.5
    // pixels of the centre's projection
    EXPECT_LT((blob->centroid - expected).norm(), 1.5)
        << camera.name << ": blob at " << blob->centroid.transpose() << " of " << blob->pixels
        << " pixels, centre projects to " << expected.transpose();
    EXPECT_GE(blob->pixels, 30) << camera.name;
    EXPECT_LE(blob->pixels, 150) << camera.name;
    // the blue of the UR5e and the table are not taken for the blue box
    EXPECT_FALSE(FindColourBlob(image, kBlue, ColourSegmentation())) << camera.name;
  }
}

// True when the ray from the camera's centre to p_W first meets geom `geom` among the geoms that
// the renders draw (groups 0 to 2): the camera sees that point of it.
bool InSight(const Simulation& simulation, const CameraModel& camera, const Eigen::Vector3d& p_W,
             int geom) {
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 0, 0, 0};
  const Eigen::Vector3d direction = p_W - camera.p_WC;
  int hit = -1;
  mj_ray(&simulation.model(), &simulation.data(), camera.p_WC.data(), direction.data(), groups, 1,
         -1, &hit);
  return hit == geom;
}

// Each object resting on each point: every camera that has the object's centre in sight sees it
// at that point (one that has not sees it there or not at all), and the cameras together see
// every object at its point; the cameras at width x height.
void ExpectEveryPointSeen(const std::string& file, const std::string& case_name, int width = 640,
                          int height = 480) {
  // the cell as the MuJoCo world builds it: with the file's unmodelled obstacles on the table
  PaperCell paper;
  paper.scenario = scenarios::TrueScenario(scenarios::LoadScenario(RepoPath(file)));
  paper.cell = worlds::BuildCell(paper.scenario);
  worlds::ResetToCase(paper.scenario, scenarios::FindCase(paper.scenario, case_name), &paper.cell);
  const scenarios::Scenario& s = paper.scenario;
  CameraObserver observer = MakeObserver(paper, CellCameras(paper.simulation(), width, height));
  const int n = static_cast<int>(s.grid.points.size());
  const int num_objects = static_cast<int>(s.objects.size());
  const int num_cameras = static_cast<int>(observer.cameras().size());
  double worst = 0.0;
  int hidden = 0;
  for (int p = 0; p < n; ++p) {
    // object o at point p + 7 o (mod n), away from the obstacles the file puts on the table
    std::vector<int> at;
    bool blocked = false;
    for (int o = 0; o < num_objects; ++o) {
      at.push_back((p + 7 * o) % n);
      blocked = blocked || scenarios::Contains(s.unmodelled.obstacles, at.back());
    }
    if (blocked) continue;
    for (int o = 0; o < num_objects; ++o) {
      PlaceObject(&paper, o, paper.Xy(s.grid.points[static_cast<std::size_t>(at[o])].name));
    }
    const WorldSnapshot snapshot = paper.simulation().Observe();
    const CameraEstimates estimates =
        observer.Estimate(paper.simulation().data(), snapshot, s.grid.table_z);
    const GridObservation seen =
        CameraObserver::DiscretizeEstimates(estimates, snapshot, paper.Grid(), {}, OptionsOf(s));
    for (int o = 0; o < num_objects; ++o) {
      const GridPoint& point = s.grid.points[static_cast<std::size_t>(at[o])];
      const std::string what = file + ": " + s.objects[o].name + " at " + point.name;
      // together
      ASSERT_TRUE(estimates.objects[o]) << what << " by both cameras";
      EXPECT_EQ(seen.objects[o], at[o]) << what << " by both cameras";
      worst = std::max(worst, (*estimates.objects[o] - paper.Xy(point.name)).norm());
      // each camera alone: its detection, at the point by the same rule
      for (int c = 0; c < num_cameras; ++c) {
        const CameraModel& camera = observer.cameras()[static_cast<std::size_t>(c)];
        const bool in_sight =
            InSight(paper.simulation(), camera, snapshot.objects[static_cast<std::size_t>(o)].p_WO,
                    paper.simulation().layout().objects[static_cast<std::size_t>(o)].geom);
        std::optional<int> alone;
        for (const CameraDetection& d : estimates.detections) {
          if (d.camera != c || d.object != o) continue;
          alone = NearestGridPoint(paper.Grid(), d.p_W.x(), d.p_W.y(), s.grid.ObjectRadius());
          // (a view partly blocked shifts the blob's centroid: bounded by the rule only)
          if (in_sight) worst = std::max(worst, (d.p_W.head<2>() - paper.Xy(point.name)).norm());
        }
        if (in_sight) {
          EXPECT_EQ(alone, at[o]) << what << " by " << camera.name;
        } else {
          ++hidden;
          EXPECT_TRUE(!alone || alone == at[o]) << what << " by " << camera.name;
        }
      }
    }
  }
  // a few millimetres of error in clear sight where the grid tolerance is 30 mm
  EXPECT_LT(worst, 0.006) << file;
  std::printf(
      "%s at %d x %d: largest estimate error %.2f mm, %d views with an object out of "
      "sight\n",
      file.c_str(), width, height, 1e3 * worst, hidden);
}

TEST_F(CameraObserverTest, EveryCameraSeesTheCubeAtEveryPointOfThePaperGrid) {
  ExpectEveryPointSeen("scenarios/data/paper.yaml", "S1a");
}

// a quarter of the pixels sees every resting object at its point too (but not every held one:
// docs/performance.md, "The camera observer")
TEST_F(CameraObserverTest, EveryCameraSeesTheCubeAtEveryPointAt320x240) {
  ExpectEveryPointSeen("scenarios/data/paper.yaml", "S1a", 320, 240);
  ExpectEveryPointSeen("scenarios/data/two_objects.yaml", "O1", 320, 240);
}

TEST_F(CameraObserverTest, EveryCameraSeesBothObjectsAtEveryPoint) {
  ExpectEveryPointSeen("scenarios/data/two_objects.yaml", "O1");
}

TEST_F(CameraObserverTest, EveryCameraSeesTheCubeInTheOtherCells) {
  ExpectEveryPointSeen("scenarios/data/moved_base.yaml", "M1");
  ExpectEveryPointSeen("scenarios/data/unknown_obstacle.yaml", "U1");
  ExpectEveryPointSeen("scenarios/data/paper_variations.yaml", "V1");
}

// Marks a detection on an image: a green box around the blob (4 pixels out) and a cross at its
// centroid.
void Mark(Image* image, const ColourBlob& blob) {
  auto put = [&](int u, int v) {
    if (u < 0 || v < 0 || u >= image->width || v >= image->height) return;
    std::uint8_t* p = image->rgb.data() + 3 * (static_cast<std::size_t>(v) * image->width + u);
    p[0] = 40;
    p[1] = 230;
    p[2] = 60;
  };
  const int u0 = blob.min_u - 4, u1 = blob.max_u + 4, v0 = blob.min_v - 4, v1 = blob.max_v + 4;
  for (int u = u0; u <= u1; ++u) {
    put(u, v0);
    put(u, v1);
  }
  for (int v = v0; v <= v1; ++v) {
    put(u0, v);
    put(u1, v);
  }
  const int cu = static_cast<int>(blob.centroid.x());
  const int cv = static_cast<int>(blob.centroid.y());
  for (int d = 8; d <= 16; ++d) {
    put(cu - d, cv);
    put(cu + d, cv);
    put(cu, cv - d);
    put(cu, cv + d);
  }
}

// The figure of docs/models.md (written when ECAIF_CAMERA_FIGURE names a PNG file): the two
// cameras (columns: overhead, front) with the cube at P7 (top row) and at UO under the UR5e's
// resting wrist (bottom row), each detection marked; the overhead camera cannot see UO.
TEST_F(CameraObserverTest, FigureOfTheDetections) {
  PaperCell paper = LoadPaperCell();
  CameraObserver observer = MakeObserver(paper, CellCameras(paper.simulation(), 640, 480));
  Image figure;
  figure.width = 2 * 640;
  figure.height = 2 * 480;
  figure.rgb.assign(static_cast<std::size_t>(figure.width) * figure.height * 3, 0);
  const char* rows[2] = {"P7", "UO"};
  for (int row = 0; row < 2; ++row) {
    PlaceObject(&paper, 0, paper.Xy(rows[row]));
    const WorldSnapshot snapshot = paper.simulation().Observe();
    const CameraEstimates estimates = observer.Estimate(paper.simulation().data(), snapshot, 0.0);
    for (int c = 0; c < 2; ++c) {
      Image image = observer.Render(paper.simulation().data(), c);
      bool seen = false;
      for (const CameraDetection& d : estimates.detections) {
        if (d.camera != c) continue;
        Mark(&image, d.blob);
        seen = true;
      }
      // the overhead camera has UO under the wrist; every other view sees the cube
      EXPECT_EQ(seen, !(row == 1 && c == 0)) << rows[row] << " camera " << c;
      for (int v = 0; v < 480; ++v) {
        std::copy_n(image.rgb.data() + static_cast<std::size_t>(v) * 640 * 3, 640 * 3,
                    figure.rgb.data() +
                        3 * ((static_cast<std::size_t>(row) * 480 + v) * figure.width + c * 640));
      }
    }
    ASSERT_TRUE(estimates.objects[0]);
    EXPECT_EQ(
        NearestGridPoint(paper.Grid(), estimates.objects[0]->x(), estimates.objects[0]->y(), 0.03),
        paper.Index(rows[row]));
  }
  if (const char* out = std::getenv("ECAIF_CAMERA_FIGURE")) WritePng(out, figure);
}

TEST_F(CameraObserverTest, OneStateRendersOneImageAndOneObservation) {
  PaperCell paper = LoadPaperCell();
  PlaceObject(&paper, 0, {-0.27, -0.03});
  const WorldSnapshot snapshot = paper.simulation().Observe();
  CameraObserver first = MakeObserver(paper, CellCameras(paper.simulation()));
  CameraObserver second = MakeObserver(paper, CellCameras(paper.simulation()));
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(first.Render(paper.simulation().data(), c).rgb,
              second.Render(paper.simulation().data(), c).rgb);
  }
  const CameraEstimates a = first.Estimate(paper.simulation().data(), snapshot, 0.0);
  const CameraEstimates b = second.Estimate(paper.simulation().data(), snapshot, 0.0);
  const CameraEstimates again = first.Estimate(paper.simulation().data(), snapshot, 0.0);
  ASSERT_TRUE(a.objects[0] && b.objects[0] && again.objects[0]);
  EXPECT_EQ(*a.objects[0], *b.objects[0]);
  EXPECT_EQ(*a.objects[0], *again.objects[0]);
  EXPECT_EQ(a.detections.size(), 2u);
  // between P7 (-0.36, 0) and P8 (-0.24, 0): nearer P8, 42 mm from it, off-centre there
  ObserverOptions options = OptionsOf(paper.scenario);
  options.centre_tolerance = 0.02;
  const GridObservation seen =
      CameraObserver::DiscretizeEstimates(a, snapshot, paper.Grid(), {}, options);
  EXPECT_EQ(seen.objects[0], paper.Index("P8"));
  EXPECT_TRUE(seen.objects_off_centre[0]);
  // the hands as the ground-truth observer sees them
  EXPECT_EQ(seen.hands, Discretize(snapshot, paper.Grid(), {}, options).hands);
}

// The observer leaves the floor out of its renders (CameraObserverOptions::hidden_geoms): that
// changes only the pixels where the floor was seen, all now the background's one colour, and no
// pixel's match of either colour, with the cube resting at every point of the paper's grid.
TEST_F(CameraObserverTest, LeavingOutTheFloorChangesNoMatch) {
  PaperCell paper = LoadPaperCell();
  CameraObserverOptions with_floor;
  with_floor.hidden_geoms.clear();
  std::vector<std::array<double, 3>> rgb;
  std::vector<double> half_heights;
  for (const scenarios::Object& object : paper.scenario.objects) {
    rgb.push_back({object.rgba[0], object.rgba[1], object.rgba[2]});
    half_heights.push_back(0.5 * object.size[2]);
  }
  CameraObserver floor(paper.simulation().model(), CellCameras(paper.simulation()), rgb,
                       half_heights, with_floor);
  CameraObserver observer = MakeObserver(paper, CellCameras(paper.simulation()));
  const ColourSegmentation segmentation;
  std::size_t changed = 0;
  for (const GridPoint& point : paper.scenario.grid.points) {
    PlaceObject(&paper, 0, paper.Xy(point.name));
    for (int c = 0; c < 2; ++c) {
      const Image a = floor.Render(paper.simulation().data(), c);
      const Image b = observer.Render(paper.simulation().data(), c);
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      std::optional<std::array<std::uint8_t, 3>> background;
      for (std::size_t i = 0; i < a.rgb.size() / 3; ++i) {
        const std::uint8_t* pa = &a.rgb[3 * i];
        const std::uint8_t* pb = &b.rgb[3 * i];
        for (const std::array<double, 3>& colour : {kRed, kBlue}) {
          ASSERT_EQ(MatchesColour(pa[0], pa[1], pa[2], colour, segmentation),
                    MatchesColour(pb[0], pb[1], pb[2], colour, segmentation))
              << point.name << ", camera " << c << ", pixel " << i;
        }
        if (std::equal(pa, pa + 3, pb)) continue;
        ++changed;
        const std::array<std::uint8_t, 3> now{pb[0], pb[1], pb[2]};
        if (!background) background = now;
        ASSERT_EQ(*background, now) << point.name << ", camera " << c << ", pixel " << i;
      }
    }
  }
  // the floor is in view
  EXPECT_GT(changed, 0u);
}

// The observer draws the round shapes (the robots' capsules and cylinders) coarser than the
// model says (CameraObserverOptions::quality): that moves the robots' outlines and shading, and
// where a link hides the cube (P2, under the UR5e's wrist, from overhead) it uncovers a sliver
// of it, but fewer pixels than a blob needs; every blob, estimate and point stays the same, with
// the cube resting at every point of the paper's grid.
TEST_F(CameraObserverTest, CoarserRoundShapesChangeNoObservation) {
  PaperCell paper = LoadPaperCell();
  CameraObserverOptions model_look;
  model_look.quality.slices = -1;
  model_look.quality.stacks = -1;
  ASSERT_GT(CameraObserverOptions().quality.slices, 0);
  ASSERT_LT(CameraObserverOptions().quality.slices,
            paper.simulation().model().vis.quality.numslices);
  std::vector<std::array<double, 3>> rgb;
  std::vector<double> half_heights;
  for (const scenarios::Object& object : paper.scenario.objects) {
    rgb.push_back({object.rgba[0], object.rgba[1], object.rgba[2]});
    half_heights.push_back(0.5 * object.size[2]);
  }
  CameraObserver fine(paper.simulation().model(), CellCameras(paper.simulation()), rgb,
                      half_heights, model_look);
  CameraObserver observer = MakeObserver(paper, CellCameras(paper.simulation()));
  const ColourSegmentation segmentation;
  const ObserverOptions options = OptionsOf(paper.scenario);
  std::size_t changed = 0;
  for (const GridPoint& point : paper.scenario.grid.points) {
    PlaceObject(&paper, 0, paper.Xy(point.name));
    for (int c = 0; c < 2; ++c) {
      const Image a = fine.Render(paper.simulation().data(), c);
      const Image b = observer.Render(paper.simulation().data(), c);
      ASSERT_EQ(a.rgb.size(), b.rgb.size());
      int rematched = 0;
      for (std::size_t i = 0; i < a.rgb.size() / 3; ++i) {
        const std::uint8_t* pa = &a.rgb[3 * i];
        const std::uint8_t* pb = &b.rgb[3 * i];
        if (std::equal(pa, pa + 3, pb)) continue;
        ++changed;
        for (const std::array<double, 3>& colour : {kRed, kBlue}) {
          rematched += MatchesColour(pa[0], pa[1], pa[2], colour, segmentation) !=
                       MatchesColour(pb[0], pb[1], pb[2], colour, segmentation);
        }
      }
      EXPECT_LT(rematched, segmentation.min_pixels) << point.name << ", camera " << c;
    }
    const WorldSnapshot snapshot = paper.simulation().Observe();
    const CameraEstimates a = fine.Estimate(paper.simulation().data(), snapshot, options.table_z);
    const CameraEstimates b =
        observer.Estimate(paper.simulation().data(), snapshot, options.table_z);
    ASSERT_TRUE(a.objects[0] && b.objects[0]) << point.name;
    EXPECT_EQ(*a.objects[0], *b.objects[0]) << point.name;
    ASSERT_EQ(a.detections.size(), b.detections.size()) << point.name;
    for (std::size_t d = 0; d < a.detections.size(); ++d) {
      EXPECT_EQ(a.detections[d].camera, b.detections[d].camera) << point.name;
      EXPECT_EQ(a.detections[d].blob.pixels, b.detections[d].blob.pixels) << point.name;
      EXPECT_EQ(a.detections[d].blob.centroid, b.detections[d].blob.centroid) << point.name;
    }
    const GridObservation seen =
        CameraObserver::DiscretizeEstimates(b, snapshot, paper.Grid(), {}, options);
    EXPECT_EQ(seen.objects[0], paper.Index(point.name));
  }
  // the coarser shapes are drawn: the robots are in view
  EXPECT_GT(changed, 0u);
}

TEST_F(CameraObserverTest, AnObjectNoCameraSeesIsMissing) {
  PaperCell paper = LoadPaperCell();
  // under the table top, out of every camera's sight
  SimState state = paper.simulation().SaveState();
  state.qpos[static_cast<std::size_t>(paper.cell.object_qpos[0]) + 2] = -0.3;
  paper.simulation().RestoreState(state);
  CameraObserver observer = MakeObserver(paper, CellCameras(paper.simulation()));
  const WorldSnapshot snapshot = paper.simulation().Observe();
  const GridObservation seen = observer.Observe(paper.simulation().data(), snapshot, paper.Grid(),
                                                {}, OptionsOf(paper.scenario));
  EXPECT_FALSE(seen.objects[0]);
  // arguments
  EXPECT_THROW(CameraObserver(paper.simulation().model(), {}, {kRed}, {0.01}),
               std::invalid_argument);
  EXPECT_THROW(CameraObserver(paper.simulation().model(), CellCameras(paper.simulation()),
                              {{0.5, 0.5, 0.5}}, {0.01}),
               std::invalid_argument);
  EXPECT_THROW(
      CameraObserver(paper.simulation().model(), CellCameras(paper.simulation()), {kRed}, {}),
      std::invalid_argument);
  std::vector<CameraModel> unknown = CellCameras(paper.simulation());
  unknown[0].name = "nope";
  EXPECT_THROW(CameraObserver(paper.simulation().model(), unknown, {kRed}, {0.01}), SimError);
  ObserverOptions noisy = OptionsOf(paper.scenario);
  noisy.noise_std = 0.01;
  EXPECT_THROW(observer.Observe(paper.simulation().data(), snapshot, paper.Grid(), {}, noisy),
               std::invalid_argument);
}

}  // namespace
}  // namespace ecaif::sim
