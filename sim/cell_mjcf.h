#pragma once

// The MJCF editing the cell assembler (sim/cell.cc) does on the documents it reads: parsing a
// file with errors that name its line, the shortest text of a number, the prefixing of a
// robot file's names and classes, the placing of its top-level bodies at the robot's base, and
// look-ups of classes and named elements. Internal to sim/: no header outside sim/ includes it.

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>

#include <tinyxml2.h>

#include "sim/cell.h"

namespace ecaif::sim::mjcf {

// The shortest decimal text ("%.*g", 6 to 17 digits) that reads back as the same double.
std::string Number(double value);

// N numbers as Number gives them, separated by single spaces ("" for N = 0).
template <std::size_t N>
std::string Numbers(const std::array<double, N>& values) {
  std::string text;
  for (std::size_t i = 0; i < N; ++i) text += (i ? " " : "") + Number(values[i]);
  return text;
}

// Throws SimError "FILE:LINE: MESSAGE" (a line below 1 is reported as 1).
[[noreturn]] void Fail(const std::string& file, int line, const std::string& message);

// Parses the MJCF file at `path` into `doc` and returns its <mujoco> root; throws SimError
// naming the file and line when the file is missing or unreadable, is not well-formed XML or
// has another root element.
tinyxml2::XMLElement* ParseMjcf(tinyxml2::XMLDocument* doc, const std::filesystem::path& path);

// The compiler angle unit a <mujoco> root declares: "radian" or "degree" ("degree" when no
// <compiler angle> says, as in MJCF).
std::string AngleUnit(const tinyxml2::XMLElement* root);

// Prefixes every name and default class defined in a robot file's root, and every reference to
// one of them (kReferenceAttributes in cell_mjcf.cc); relative file names become absolute,
// against the folder of `robot_file` and its compiler's meshdir or texturedir.
void PrefixRobot(tinyxml2::XMLElement* root, const std::string& prefix,
                 const std::filesystem::path& robot_file);

// Places a top-level body of a robot at the robot's pose (xyz in m, rpy in rad): directly when
// the body has no pose of its own, composed with it otherwise (pos and quat, or pos and euler,
// the euler angles in degrees when `degrees`). A body posed by axisangle, xyaxes or zaxis, or a
// quat or euler with the wrong count of numbers, throws SimError naming `file` and its line.
void PlaceBody(tinyxml2::XMLElement* body, const RobotPlacement& robot, bool degrees,
               const std::string& file);

// True when some <default class="name"> exists below `root`.
bool HasClass(tinyxml2::XMLElement* root, const std::string& name);

// True when some element of kind `tag` with the name `name` exists below `root`.
bool HasNamed(tinyxml2::XMLElement* root, const char* tag, const std::string& name);

}  // namespace ecaif::sim::mjcf
