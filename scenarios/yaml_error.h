#pragma once

// The one shape of every error message about a YAML input file (scenarios, sweeps, expected
// bands): "FILE:LINE:COLUMN: what was expected, found what", with 1-based line and column.

#include <string>

#include <yaml-cpp/mark.h>

namespace ecaif::scenarios {

// Returns "FILE:LINE:COLUMN" for `mark` in `file`, 1-based. A mark without a position (a node
// that the loader made, or an empty document) points at the start of the file, 1:1.
std::string YamlLocation(const std::string& file, const YAML::Mark& mark);

// Throws Error (an exception type constructible from a std::string, e.g. a std::runtime_error)
// whose message is YamlLocation(file, mark) + ": " + what.
template <typename Error>
[[noreturn]] void ThrowYamlError(const std::string& file, const YAML::Mark& mark,
                                 const std::string& what) {
  throw Error(YamlLocation(file, mark) + ": " + what);
}

}  // namespace ecaif::scenarios
