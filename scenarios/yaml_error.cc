#include "scenarios/yaml_error.h"

namespace ecaif::scenarios {

std::string YamlLocation(const std::string& file, const YAML::Mark& mark) {
  const bool placed = mark.line >= 0;
  const int line = placed ? mark.line + 1 : 1;
  const int column = placed ? mark.column + 1 : 1;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace ecaif::scenarios
