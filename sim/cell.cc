// The cell assembler (sim/cell.h): the spec checked, then the scene, the robots, the table,
// cameras, grid markers and objects written into one MJCF document and compiled from memory.

#include "sim/cell.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <utility>

#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <Eigen/Geometry>

#include "sim/camera_observer.h"
#include "sim/cell_mjcf.h"

namespace ecaif::sim {
namespace {

namespace fs = std::filesystem;
using mjcf::Fail;
using mjcf::Number;
using mjcf::Numbers;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// sections of the scene that come before the robots (they configure the compiler and physics)
const std::set<std::string> kHeaderSections = {"compiler", "option", "size", "visual", "statistic"};
// sections a robot file may contribute
const std::set<std::string> kRobotSections = {"default",  "asset",    "worldbody",
                                              "equality", "actuator", "tendon",
                                              "contact",  "sensor",   "custom"};

void CheckSpec(const CellSpec& spec) {
  std::set<std::string> prefixes;
  for (const RobotPlacement& robot : spec.robots) {
    if (robot.prefix.empty()) {
      throw SimError("cell '" + spec.name + "': expected a name prefix for robot model " +
                     robot.model.string() + ", found an empty one");
    }
    if (!prefixes.insert(robot.prefix).second) {
      throw SimError("cell '" + spec.name + "': expected distinct robot prefixes, found '" +
                     robot.prefix + "' twice");
    }
  }
  std::set<std::string> objects;
  for (const ObjectPlacement& object : spec.objects) {
    if (object.name.empty() || !objects.insert(object.name).second) {
      throw SimError("cell '" + spec.name + "': expected distinct non-empty object names, found '" +
                     object.name + "'");
    }
    const bool positive = object.mass > 0 && std::all_of(object.size.begin(), object.size.end(),
                                                         [](double s) { return s > 0; });
    if (!positive) {
      throw SimError("cell '" + spec.name + "': expected a positive size and mass for object '" +
                     object.name + "'");
    }
  }
  std::set<std::string> obstacles;
  for (const ObstaclePlacement& obstacle : spec.obstacles) {
    if (obstacle.name.empty() || !obstacles.insert(obstacle.name).second) {
      throw SimError("cell '" + spec.name +
                     "': expected distinct non-empty obstacle names, found '" + obstacle.name +
                     "'");
    }
    if (!std::all_of(obstacle.size.begin(), obstacle.size.end(), [](double e) { return e > 0; })) {
      throw SimError("cell '" + spec.name + "': expected a positive size for obstacle '" +
                     obstacle.name + "'");
    }
  }
  std::set<std::string> cameras = {"overhead", "front"};
  for (const CameraPlacement& camera : spec.cameras) {
    if (camera.name.empty() || !cameras.insert(camera.name).second) {
      throw SimError("cell '" + spec.name +
                     "': expected distinct non-empty camera names other than overhead and "
                     "front, found '" +
                     camera.name + "'");
    }
    const Eigen::Vector3d position(camera.position.data());
    const Eigen::Vector3d look_at(camera.look_at.data());
    if ((look_at - position).norm() < 1e-9 || !(camera.fovy > 0.0 && camera.fovy < 180.0)) {
      throw SimError("cell '" + spec.name + "': expected camera '" + camera.name +
                     "' to look at a point other than its position, with fovy in (0, 180)");
    }
  }
}

}  // namespace

TablePlacement TableAround(const CellSpec& spec, double margin, double thickness) {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  bool first = true;
  auto cover = [&](double x, double y) {
    x_min = first ? x : std::min(x_min, x);
    x_max = first ? x : std::max(x_max, x);
    y_min = first ? y : std::min(y_min, y);
    y_max = first ? y : std::max(y_max, y);
    first = false;
  };
  for (const GridPoint& p : spec.grid) cover(p.xy[0], p.xy[1]);
  for (const RobotPlacement& r : spec.robots) cover(r.xyz[0], r.xyz[1]);
  TablePlacement table;
  table.center = {0.5 * (x_min + x_max), 0.5 * (y_min + y_max)};
  table.size = {x_max - x_min + 2 * margin, y_max - y_min + 2 * margin};
  table.thickness = thickness;
  return table;
}

namespace {

// Sets the class `name` on `e` when the scene defines it (else MuJoCo's defaults apply).
void SetClassIfDefined(XMLElement* e, XMLElement* scene, const char* name) {
  if (scene != nullptr && mjcf::HasClass(scene, name)) e->SetAttribute("class", name);
}

// The scene's header sections (compiler, physics options, ...) into the cell; without a scene,
// the compiler settings the robot files assume. A <keyframe> in the scene is refused.
void AddSceneHeader(XMLDocument& out, XMLElement* cell, XMLElement* scene,
                    const std::string& scene_file) {
  if (scene == nullptr) {
    XMLElement* compiler = out.NewElement("compiler");
    compiler->SetAttribute("angle", "radian");
    compiler->SetAttribute("autolimits", "true");
    cell->InsertEndChild(compiler);
    return;
  }
  for (XMLElement* e = scene->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), "keyframe") == 0) {
      Fail(scene_file, e->GetLineNum(),
           "expected no <keyframe> in a scene (the cell's initial state comes from the "
           "scenario), found one");
    }
    if (kHeaderSections.count(e->Name())) cell->InsertEndChild(e->DeepClone(&out));
  }
}

// One robot file's sections into the cell, its names prefixed and its top-level bodies placed
// at the robot's base; `angle` is the scene's compiler angle unit, which the file must share.
void AddRobot(XMLDocument& out, XMLElement* cell, const RobotPlacement& robot,
              const std::string& angle) {
  XMLDocument doc;
  XMLElement* root = mjcf::ParseMjcf(&doc, robot.model);
  const std::string file = robot.model.string();
  if (mjcf::AngleUnit(root) != angle) {
    Fail(file, root->GetLineNum(),
         "expected compiler angle=\"" + angle + "\" as in the scene, found \"" +
             mjcf::AngleUnit(root) + "\"");
  }
  mjcf::PrefixRobot(root, robot.prefix, fs::absolute(robot.model));
  for (XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string section = e->Name();
    if (section == "keyframe") {
      Fail(file, e->GetLineNum(), "expected no <keyframe> in a robot file, found one");
    }
    if (kHeaderSections.count(section)) continue;
    if (!kRobotSections.count(section)) {
      Fail(file, e->GetLineNum(),
           "expected one of the sections default, asset, worldbody, "
           "equality, actuator, tendon, contact, sensor, custom, found <" +
               section + ">");
    }
    if (section == "default" && e->FirstAttribute() != nullptr) {
      Fail(file, e->GetLineNum(),
           "expected the top-level <default> to hold named classes only, found attributes");
    }
    if (section == "worldbody") {
      for (XMLElement* child = e->FirstChildElement(); child != nullptr;
           child = child->NextSiblingElement()) {
        if (std::strcmp(child->Name(), "body") != 0) {
          Fail(file, child->GetLineNum(),
               std::string("expected only bodies at the top of <worldbody>, found <") +
                   child->Name() + ">");
        }
        mjcf::PlaceBody(child, robot, angle == "degree", file);
      }
    }
    cell->InsertEndChild(e->DeepClone(&out));
  }
}

// The scene's sections other than its header and world body, then the objects' materials.
void AddSceneSectionsAndMaterials(XMLDocument& out, XMLElement* cell, XMLElement* scene,
                                  const CellSpec& spec) {
  if (scene != nullptr) {
    for (XMLElement* e = scene->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
      if (kHeaderSections.count(e->Name())) continue;
      if (std::strcmp(e->Name(), "worldbody") == 0) continue;
      cell->InsertEndChild(e->DeepClone(&out));
    }
  }
  XMLElement* asset = out.NewElement("asset");
  for (const ObjectPlacement& object : spec.objects) {
    XMLElement* material = out.NewElement("material");
    material->SetAttribute("name", (object.name + "_material").c_str());
    material->SetAttribute("rgba", Numbers(object.rgba).c_str());
    asset->InsertEndChild(material);
  }
  if (!spec.objects.empty()) cell->InsertEndChild(asset);
}

// The scene's world-body elements, the table (its top at spec.table_z) and the obstacles.
void AddSceneWorldTableAndObstacles(XMLDocument& out, XMLElement* world, XMLElement* scene,
                                    const CellSpec& spec, const TablePlacement& table) {
  if (scene != nullptr) {
    for (XMLElement* e = scene->FirstChildElement("worldbody"); e != nullptr;
         e = e->NextSiblingElement("worldbody")) {
      for (XMLElement* child = e->FirstChildElement(); child != nullptr;
           child = child->NextSiblingElement()) {
        world->InsertEndChild(child->DeepClone(&out));
      }
    }
  }
  XMLElement* table_geom = out.NewElement("geom");
  table_geom->SetAttribute("name", "table");
  SetClassIfDefined(table_geom, scene, "cell_table");
  table_geom->SetAttribute("type", "box");
  table_geom->SetAttribute(
      "size",
      Numbers<3>({0.5 * table.size[0], 0.5 * table.size[1], 0.5 * table.thickness}).c_str());
  table_geom->SetAttribute(
      "pos",
      Numbers<3>({table.center[0], table.center[1], spec.table_z - 0.5 * table.thickness}).c_str());
  world->InsertEndChild(table_geom);
  for (const ObstaclePlacement& obstacle : spec.obstacles) {
    XMLElement* geom = out.NewElement("geom");
    geom->SetAttribute("name", obstacle.name.c_str());
    SetClassIfDefined(geom, scene, "cell_table");
    geom->SetAttribute("type", "box");
    geom->SetAttribute(
        "size", Numbers<3>({0.5 * obstacle.size[0], 0.5 * obstacle.size[1], 0.5 * obstacle.size[2]})
                    .c_str());
    geom->SetAttribute("pos", Numbers(obstacle.xyz).c_str());
    geom->SetAttribute("rgba", "0.35 0.38 0.45 1");
    world->InsertEndChild(geom);
  }
}

// Cameras framing the table, one from above and one from the front (-y) at 37 degrees down,
// unless the scene has cameras of those names; then the spec's placed cameras.
void AddCameras(XMLDocument& out, XMLElement* world, XMLElement* scene, const CellSpec& spec,
                const TablePlacement& table) {
  const double reach = 0.5 * std::hypot(table.size[0], table.size[1]);
  const double cx = table.center[0];
  const double cy = table.center[1];
  if (scene == nullptr || !mjcf::HasNamed(scene, "camera", "overhead")) {
    XMLElement* camera = out.NewElement("camera");
    camera->SetAttribute("name", "overhead");
    camera->SetAttribute("pos", Numbers<3>({cx, cy, spec.table_z + 1.9 * reach}).c_str());
    camera->SetAttribute("xyaxes", "1 0 0 0 1 0");
    camera->SetAttribute("fovy", "45");
    world->InsertEndChild(camera);
  }
  if (scene == nullptr || !mjcf::HasNamed(scene, "camera", "front")) {
    const double distance = 2.1 * reach;
    XMLElement* camera = out.NewElement("camera");
    camera->SetAttribute("name", "front");
    camera->SetAttribute(
        "pos", Numbers<3>({cx, cy - 0.8 * distance, spec.table_z + 0.6 * distance}).c_str());
    camera->SetAttribute("xyaxes", "1 0 0 0 0.6 0.8");
    camera->SetAttribute("fovy", "50");
    world->InsertEndChild(camera);
  }
  for (const CameraPlacement& placement : spec.cameras) {
    const Eigen::Matrix3d R = LookAtRotation(Eigen::Vector3d(placement.position.data()),
                                             Eigen::Vector3d(placement.look_at.data()));
    XMLElement* camera = out.NewElement("camera");
    camera->SetAttribute("name", placement.name.c_str());
    camera->SetAttribute("pos", Numbers(placement.position).c_str());
    camera->SetAttribute(
        "xyaxes", Numbers<6>({R(0, 0), R(1, 0), R(2, 0), R(0, 1), R(1, 1), R(2, 1)}).c_str());
    camera->SetAttribute("fovy", Number(placement.fovy).c_str());
    world->InsertEndChild(camera);
  }
}

// A marker site per grid point on the table top, then a free box body per object.
void AddGridAndObjects(XMLDocument& out, XMLElement* world, XMLElement* scene,
                       const CellSpec& spec) {
  for (const GridPoint& point : spec.grid) {
    XMLElement* site = out.NewElement("site");
    site->SetAttribute("name", ("grid_" + point.name).c_str());
    SetClassIfDefined(site, scene, "cell_grid");
    site->SetAttribute("pos", Numbers<3>({point.xy[0], point.xy[1], spec.table_z}).c_str());
    world->InsertEndChild(site);
  }
  for (const ObjectPlacement& object : spec.objects) {
    XMLElement* body = out.NewElement("body");
    body->SetAttribute("name", object.name.c_str());
    body->SetAttribute("pos", Numbers(object.xyz).c_str());
    XMLElement* joint = out.NewElement("freejoint");
    joint->SetAttribute("name", (object.name + "_free").c_str());
    body->InsertEndChild(joint);
    XMLElement* geom = out.NewElement("geom");
    geom->SetAttribute("name", (object.name + "_geom").c_str());
    SetClassIfDefined(geom, scene, "cell_object");
    geom->SetAttribute("type", "box");
    geom->SetAttribute(
        "size",
        Numbers<3>({0.5 * object.size[0], 0.5 * object.size[1], 0.5 * object.size[2]}).c_str());
    geom->SetAttribute("mass", Number(object.mass).c_str());
    geom->SetAttribute("material", (object.name + "_material").c_str());
    body->InsertEndChild(geom);
    world->InsertEndChild(body);
  }
}

}  // namespace

std::string AssembleCellXml(const CellSpec& spec) {
  CheckSpec(spec);
  XMLDocument out;
  XMLElement* cell = out.NewElement("mujoco");
  cell->SetAttribute("model", spec.name.c_str());
  out.InsertEndChild(cell);

  XMLDocument scene_doc;
  XMLElement* scene = nullptr;
  if (!spec.scene.empty()) scene = mjcf::ParseMjcf(&scene_doc, spec.scene);
  AddSceneHeader(out, cell, scene, spec.scene.string());
  const std::string angle = scene != nullptr ? mjcf::AngleUnit(scene) : "radian";
  for (const RobotPlacement& robot : spec.robots) AddRobot(out, cell, robot, angle);
  AddSceneSectionsAndMaterials(out, cell, scene, spec);

  XMLElement* world = out.NewElement("worldbody");
  cell->InsertEndChild(world);
  const TablePlacement table = spec.table ? *spec.table : TableAround(spec);
  AddSceneWorldTableAndObstacles(out, world, scene, spec, table);
  AddCameras(out, world, scene, spec, table);
  AddGridAndObjects(out, world, scene, spec);

  tinyxml2::XMLPrinter printer;
  out.Print(&printer);
  return printer.CStr();
}

MjModelPtr LoadModelFromXml(const std::string& xml, const std::string& label) {
  InstallMujocoHandlers();
  // the VFS is large (2000 names of 1000 bytes): on the heap
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string filename = "ecaif_cell.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), filename.c_str(), static_cast<int>(xml.size())) != 0) {
    throw SimError("cannot load '" + label + "': the virtual file system refused the document");
  }
  const int index = mj_findFileVFS(vfs.get(), filename.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  MjModelPtr model;
  try {
    model = LoadModel(filename, vfs.get());
  } catch (const SimError& e) {
    mj_deleteVFS(vfs.get());
    std::string message = e.what();
    const std::string from = "'" + filename + "'";
    const std::size_t at = message.find(from);
    if (at != std::string::npos) message.replace(at, from.size(), "'" + label + "'");
    throw SimError(message);
  }
  mj_deleteVFS(vfs.get());
  return model;
}

MjModelPtr LoadCellModel(const CellSpec& spec) {
  return LoadModelFromXml(AssembleCellXml(spec), spec.name);
}

}  // namespace ecaif::sim
