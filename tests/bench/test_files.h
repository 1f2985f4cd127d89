#pragma once

// Helpers shared by the bench tests: the paper's scenario and reading a result file back.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ecaif::bench::testing_files {

// The paper's scenario file, relative to the repository root (the tests' working directory).
inline constexpr char kPaper[] = "scenarios/data/paper.yaml";

// Returns the whole content of the file at `path` ("" when it cannot be read).
inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace ecaif::bench::testing_files
