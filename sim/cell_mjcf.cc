// The MJCF editing of the cell assembler (sim/cell_mjcf.h): parsing, number text, prefixing a
// robot file's names, placing its top-level bodies, class and name look-ups.

#include "sim/cell_mjcf.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace ecaif::sim::mjcf {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// attributes that name an element (or a default class) defined elsewhere in the same file
const std::set<std::string> kReferenceAttributes = {
    "material", "texture", "mesh",       "hfield",    "skin",         "joint",    "joint1",
    "joint2",   "tendon",  "tendon1",    "tendon2",   "site",         "sidesite", "body",
    "body1",    "body2",   "geom",       "geom1",     "geom2",        "actuator", "objname",
    "refname",  "target",  "slidersite", "cranksite", "jointinparent"};
// attributes that name a file
const std::set<std::string> kFileAttributes = {"file",     "fileright", "fileleft", "fileup",
                                               "filedown", "filefront", "fileback"};

std::string Location(const std::string& file, int line) {
  return file + ":" + std::to_string(std::max(line, 1));
}

// The value of a compiler attribute of a root, or "" when none.
std::string CompilerAttribute(const XMLElement* root, const char* name) {
  for (const XMLElement* e = root->FirstChildElement("compiler"); e != nullptr;
       e = e->NextSiblingElement("compiler")) {
    if (const char* value = e->Attribute(name)) return value;
  }
  return "";
}

template <typename Visit>
void ForEachElement(XMLElement* root, const Visit& visit) {
  for (XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    visit(e);
    ForEachElement(e, visit);
  }
}

// Rotation of MJCF euler="xyz" angles (rad): intrinsic x, then y, then z.
Eigen::Quaterniond EulerXyz(const std::array<double, 3>& rpy) {
  return Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ());
}

std::vector<double> ParseNumbers(const char* text) {
  std::vector<double> values;
  std::istringstream in(text != nullptr ? text : "");
  double v = 0.0;
  while (in >> v) values.push_back(v);
  return values;
}

}  // namespace

// shortest decimal text that reads back as the same double
std::string Number(double value) {
  char buffer[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

[[noreturn]] void Fail(const std::string& file, int line, const std::string& message) {
  throw SimError(Location(file, line) + ": " + message);
}

// Parses an MJCF file and returns its <mujoco> root.
XMLElement* ParseMjcf(XMLDocument* doc, const fs::path& path) {
  const std::string file = path.string();
  if (doc->LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    const int line = doc->ErrorLineNum();
    if (doc->ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
        doc->ErrorID() == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED) {
      Fail(file, 1, "expected a readable MJCF file, found none");
    }
    Fail(file, line, std::string("expected well-formed XML, found: ") + doc->ErrorName());
  }
  XMLElement* root = doc->RootElement();
  if (root == nullptr || std::strcmp(root->Name(), "mujoco") != 0) {
    Fail(file, root != nullptr ? root->GetLineNum() : 1,
         std::string("expected a <mujoco> root element, found ") +
             (root != nullptr ? "<" + std::string(root->Name()) + ">" : "none"));
  }
  return root;
}

// The compiler angle unit a <mujoco> root declares ("degree" when it says nothing, as in MJCF).
std::string AngleUnit(const XMLElement* root) {
  for (const XMLElement* e = root->FirstChildElement("compiler"); e != nullptr;
       e = e->NextSiblingElement("compiler")) {
    if (const char* angle = e->Attribute("angle")) return angle;
  }
  return "degree";
}

// Prefixes every name and default class defined in a robot file, and every reference to one of
// them; relative file names become absolute (against the robot's folder and its compiler's
// meshdir/texturedir).
void PrefixRobot(XMLElement* root, const std::string& prefix, const fs::path& robot_file) {
  std::set<std::string> names;
  std::set<std::string> classes;
  ForEachElement(root, [&](XMLElement* e) {
    if (std::strcmp(e->Name(), "default") == 0) {
      if (const char* c = e->Attribute("class")) classes.insert(c);
    } else if (const char* n = e->Attribute("name")) {
      names.insert(n);
    }
  });
  const fs::path folder = robot_file.parent_path();
  const fs::path meshdir = folder / CompilerAttribute(root, "meshdir");
  const fs::path texturedir = folder / CompilerAttribute(root, "texturedir");
  ForEachElement(root, [&](XMLElement* e) {
    const bool is_default = std::strcmp(e->Name(), "default") == 0;
    std::vector<std::pair<std::string, std::string>> changes;
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string key = a->Name();
      const std::string value = a->Value();
      if (key == "name" && !is_default) {
        changes.emplace_back(key, prefix + value);
      } else if (key == "class" || key == "childclass") {
        if (classes.count(value)) changes.emplace_back(key, prefix + value);
      } else if (kReferenceAttributes.count(key) && names.count(value)) {
        changes.emplace_back(key, prefix + value);
      } else if (kFileAttributes.count(key) && fs::path(value).is_relative()) {
        const fs::path base = std::strcmp(e->Name(), "texture") == 0 ? texturedir : meshdir;
        changes.emplace_back(key, (base / value).lexically_normal().string());
      }
    }
    for (const auto& [key, value] : changes) e->SetAttribute(key.c_str(), value.c_str());
  });
}

// Places a top-level body of a robot at the robot's pose: directly when the body has no pose
// of its own, composed with it otherwise (pos and quat, or pos and euler).
void PlaceBody(XMLElement* body, const RobotPlacement& robot, bool degrees,
               const std::string& file) {
  for (const char* unsupported : {"axisangle", "xyaxes", "zaxis"}) {
    if (body->Attribute(unsupported) != nullptr) {
      Fail(file, body->GetLineNum(),
           std::string("expected a top-level body posed by pos, quat or euler only, found ") +
               unsupported);
    }
  }
  const double unit = degrees ? 180.0 / 3.14159265358979323846 : 1.0;
  const char* pos = body->Attribute("pos");
  const char* quat = body->Attribute("quat");
  const char* euler = body->Attribute("euler");
  if (pos == nullptr && quat == nullptr && euler == nullptr) {
    body->SetAttribute("pos", Numbers(robot.xyz).c_str());
    body->SetAttribute(
        "euler",
        Numbers<3>({robot.rpy[0] * unit, robot.rpy[1] * unit, robot.rpy[2] * unit}).c_str());
    return;
  }
  const std::vector<double> p = ParseNumbers(pos);
  Eigen::Vector3d p_local =
      p.size() == 3 ? Eigen::Vector3d(p[0], p[1], p[2]) : Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_local = Eigen::Quaterniond::Identity();
  if (quat != nullptr) {
    const std::vector<double> q = ParseNumbers(quat);
    if (q.size() != 4) Fail(file, body->GetLineNum(), "expected quat with 4 numbers");
    q_local = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  } else if (euler != nullptr) {
    const std::vector<double> e = ParseNumbers(euler);
    if (e.size() != 3) Fail(file, body->GetLineNum(), "expected euler with 3 numbers");
    q_local = EulerXyz({e[0] / unit, e[1] / unit, e[2] / unit});
  }
  const Eigen::Quaterniond q_base = EulerXyz(robot.rpy);
  const Eigen::Vector3d p_W =
      Eigen::Vector3d(robot.xyz[0], robot.xyz[1], robot.xyz[2]) + q_base * p_local;
  const Eigen::Quaterniond q_W = (q_base * q_local).normalized();
  body->DeleteAttribute("euler");
  body->SetAttribute("pos", Numbers<3>({p_W.x(), p_W.y(), p_W.z()}).c_str());
  body->SetAttribute("quat", Numbers<4>({q_W.w(), q_W.x(), q_W.y(), q_W.z()}).c_str());
}

// True when some <default class="name"> exists below `root`.
bool HasClass(XMLElement* root, const std::string& name) {
  bool found = false;
  ForEachElement(root, [&](XMLElement* e) {
    if (std::strcmp(e->Name(), "default") == 0 && e->Attribute("class") &&
        name == e->Attribute("class")) {
      found = true;
    }
  });
  return found;
}

// True when some element named `name` of kind `tag` exists below `root`.
bool HasNamed(XMLElement* root, const char* tag, const std::string& name) {
  bool found = false;
  ForEachElement(root, [&](XMLElement* e) {
    if (std::strcmp(e->Name(), tag) == 0 && e->Attribute("name") && name == e->Attribute("name")) {
      found = true;
    }
  });
  return found;
}

}  // namespace ecaif::sim::mjcf
