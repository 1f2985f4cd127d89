// The readers and writers of the scenario format's values, and its one way to fail
// (scenarios/scenario_yaml.h).

#include "scenarios/scenario_yaml.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "scenarios/yaml_error.h"

namespace ecaif::scenarios::internal {

namespace fs = std::filesystem;

void FailAt(const Context& ctx, const YAML::Mark& mark, const std::string& message) {
  // an override's value sits after "KEY=" on its one line
  YAML::Mark shifted = mark;
  if (shifted.line == 0) shifted.column += ctx.column_offset;
  ThrowYamlError<ScenarioError>(ctx.label, shifted, message);
}

void Fail(const Context& ctx, const YAML::Node& node, const std::string& message) {
  // nodes made by the loader (an override's keys) have no mark: they point at the start
  FailAt(ctx, node.IsDefined() ? node.Mark() : YAML::Mark::null_mark(), message);
}

// describes a node for "found ..." parts of messages
std::string Found(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "an unknown node";
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

namespace {

// CheckMap's check of one key of the map at `path`: a scalar, one of `allowed`, and not one of
// `seen`, which it joins
void CheckKey(const Context& ctx, const YAML::Node& key_node, const std::string& path,
              const std::vector<std::string>& allowed, std::set<std::string>* seen) {
  if (!key_node.IsScalar()) {
    Fail(ctx, key_node, "expected a key name in " + path + ", found " + Found(key_node));
  }
  const std::string& key = key_node.Scalar();
  if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
    Fail(ctx, key_node,
         "expected one of " + Join(allowed) + " in " + path + ", found unknown key '" + key + "'");
  }
  if (!seen->insert(key).second) {
    Fail(ctx, key_node, "expected each key once in " + path + ", found '" + key + "' twice");
  }
}

}  // namespace

void CheckMap(const Context& ctx, const YAML::Node& node, const std::string& path,
              const std::vector<std::string>& allowed) {
  if (!node.IsMap()) Fail(ctx, node, "expected a map for " + path + ", found " + Found(node));
  std::set<std::string> seen;
  for (const auto& item : node) CheckKey(ctx, item.first, path, allowed, &seen);
}

std::string ReadString(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) Fail(ctx, node, "expected a string for " + path + ", found " + Found(node));
  return node.Scalar();
}

// a name that can appear inside Move(ROBOT,POINT) and a CSV field
std::string ReadName(const Context& ctx, const YAML::Node& node, const std::string& path) {
  std::string name = ReadString(ctx, node, path);
  if (name.empty() || name.find_first_of(" \t,()\"=.") != std::string::npos) {
    Fail(ctx, node,
         "expected a non-empty name without spaces, commas, dots, quotes, '=' or parentheses for " +
             path + ", found '" + name + "'");
  }
  return name;
}

double ReadDouble(const Context& ctx, const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    Fail(ctx, node, "expected a number for " + path + ", found " + Found(node));
  }
  if (!std::isfinite(value)) {
    Fail(ctx, node, "expected a finite number for " + path + ", found " + Found(node));
  }
  return value;
}

double ReadDoubleIn(const Context& ctx, const YAML::Node& node, const std::string& path, double lo,
                    bool lo_open, double hi, bool hi_open) {
  const double value = ReadDouble(ctx, node, path);
  const bool low_ok = lo_open ? value > lo : value >= lo;
  const bool high_ok = hi_open ? value < hi : value <= hi;
  if (!low_ok || !high_ok) {
    std::ostringstream range;
    range << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
    Fail(ctx, node,
         "expected a number in " + range.str() + " for " + path + ", found " + Found(node));
  }
  return value;
}

int ReadInt(const Context& ctx, const YAML::Node& node, const std::string& path, int lo, int hi) {
  int value = 0;
  if (!node.IsScalar() || !YAML::convert<int>::decode(node, value)) {
    Fail(ctx, node, "expected an integer for " + path + ", found " + Found(node));
  }
  if (value < lo || value > hi) {
    Fail(ctx, node,
         "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] for " +
             path + ", found " + Found(node));
  }
  return value;
}

bool ReadBool(const Context& ctx, const YAML::Node& node, const std::string& path) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    Fail(ctx, node, "expected true or false for " + path + ", found " + Found(node));
  }
  return value;
}

std::vector<double> ReadNumbers(const Context& ctx, const YAML::Node& node,
                                const std::string& path) {
  if (!node.IsSequence()) {
    Fail(ctx, node, "expected a list of numbers for " + path + ", found " + Found(node));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < node.size(); ++i) {
    values.push_back(ReadDouble(ctx, node[i], path + "[" + std::to_string(i) + "]"));
  }
  return values;
}

namespace {

std::vector<std::string> PointNames(const Grid& grid) {
  std::vector<std::string> names;
  for (const GridPoint& p : grid.points)
    names.push_back(p.alias.empty() ? p.name : p.name + "/" + p.alias);
  return names;
}

}  // namespace

int ReadPoint(const Context& ctx, const YAML::Node& node, const Grid& grid,
              const std::string& path) {
  const std::string name = ReadString(ctx, node, path);
  const int index = FindPoint(grid, name);
  if (index < 0) {
    Fail(ctx, node,
         "expected a grid point (" + Join(PointNames(grid)) + ") for " + path + ", found '" + name +
             "'");
  }
  return index;
}

// a set of points, returned sorted in grid order
std::vector<int> ReadPointSet(const Context& ctx, const YAML::Node& node, const Grid& grid,
                              const std::string& path, bool allow_empty) {
  if (!node.IsSequence()) {
    Fail(ctx, node, "expected a list of grid points for " + path + ", found " + Found(node));
  }
  if (node.size() == 0 && !allow_empty) {
    Fail(ctx, node,
         "expected a non-empty list of grid points for " + path + ", found an empty list");
  }
  std::vector<int> points;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const int p = ReadPoint(ctx, node[i], grid, path + "[" + std::to_string(i) + "]");
    if (std::find(points.begin(), points.end(), p) != points.end()) {
      Fail(ctx, node[i],
           "expected each point once in " + path + ", found " + grid.points[p].name + " twice");
    }
    points.push_back(p);
  }
  std::sort(points.begin(), points.end());
  return points;
}

std::string ResolvePath(const Context& ctx, const std::string& path) {
  if (path.empty()) return path;
  fs::path p(path);
  if (p.is_relative()) p = fs::path(ctx.base_dir) / p;
  return p.lexically_normal().string();
}

YAML::Node LoadYaml(const Context& ctx, const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    FailAt(ctx, e.mark, "expected valid YAML, found a syntax error: " + e.msg);
  }
}

// shortest text that reads back as the same double
std::string FormatDouble(double value) {
  char buffer[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  std::string text(buffer);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

void EmitNumbers(YAML::Emitter& out, const double* values, std::size_t n) {
  out << YAML::Flow << YAML::BeginSeq;
  for (std::size_t i = 0; i < n; ++i) out << FormatDouble(values[i]);
  out << YAML::EndSeq;
}

void EmitPoints(YAML::Emitter& out, const Grid& grid, const std::vector<int>& points) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int p : points) out << PointLabel(grid, p);
  out << YAML::EndSeq;
}

}  // namespace ecaif::scenarios::internal
