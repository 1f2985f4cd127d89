// The corpus of bad input files (tests/testdata/bad/): every file a user can hand in that is
// wrong in one way, each with the one-line message it must produce (NAME.expected beside it;
// {dir} stands for the corpus folder's absolute path).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "bench/cli/check_command.h"
#include "bench/run/sweep.h"
#include "io/model_file.h"
#include "scenarios/mujoco_world.h"
#include "scenarios/scenario.h"

namespace ecaif::bench {
namespace {

const std::filesystem::path kCorpus = "tests/testdata/bad";

// Returns the expected message of `input`, with {dir} replaced.
std::string Expected(const std::filesystem::path& input) {
  std::ifstream in(std::filesystem::path(input).replace_extension(".expected"));
  std::string line;
  std::getline(in, line);
  const std::string dir = std::filesystem::absolute(kCorpus).lexically_normal().string();
  for (std::size_t at = line.find("{dir}"); at != std::string::npos; at = line.find("{dir}")) {
    line.replace(at, 5, dir);
  }
  return line;
}

// Returns the message that loading `input` with the loader for its kind produces ("" if none).
std::string Message(const std::filesystem::path& input) {
  const std::string name = input.filename().string();
  try {
    if (name.rfind("scenario_", 0) == 0) {
      const scenarios::Scenario s = scenarios::LoadScenario(input.string());
      scenarios::MujocoWorld world(s);  // the MJCF it names must load too
    } else if (name.rfind("model_", 0) == 0) {
      io::LoadModelFile(input);
    } else if (name.rfind("expect_", 0) == 0) {
      LoadExpectations(input);
    } else if (name.rfind("sweep_", 0) == 0) {
      LoadSweep(input.string());
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BadInputTest, EveryFileOfTheCorpusGetsItsMessage) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus)) {
    const std::filesystem::path input = entry.path();
    const std::string extension = input.extension().string();
    if (extension != ".yaml" && extension != ".json") continue;
    ++files;
    ASSERT_TRUE(
        std::filesystem::exists(std::filesystem::path(input).replace_extension(".expected")))
        << input;
    const std::string message = Message(input);
    EXPECT_EQ(message, Expected(input)) << input;
    EXPECT_EQ(message.find('\n'), std::string::npos) << input << ": not one line";
  }
  EXPECT_GE(files, 16);
}

}  // namespace
}  // namespace ecaif::bench
