// Bad input, one kind of mistake at a time, each with the one-line message it must produce.
//
// Scenario mistakes are edits of scenarios/data/paper.yaml itself (kScenarioEdits), so they
// follow the paper's scenario as it changes: each edited text is written to a file of its own
// and loaded, and its message must name that file, the line of the edit and what was expected.
// The other formats (model files, expected bands, sweeps) are small files of their own in
// tests/testdata/bad/, each with NAME.expected beside it ({dir} stands for the corpus folder's
// absolute path).

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "bench/output/expectations.h"
#include "bench/output/output_files.h"
#include "bench/run/sweep.h"
#include "io/model_file.h"
#include "scenarios/scenario.h"
#include "worlds/mujoco_world.h"

namespace ecaif::bench {
namespace {

const std::filesystem::path kCorpus = "tests/testdata/bad";
const std::filesystem::path kPaper = "scenarios/data/paper.yaml";

// Returns `text` with every `from` replaced by `to`.
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The corpus folder's absolute path, for {dir}.
std::string CorpusDir() { return std::filesystem::absolute(kCorpus).lexically_normal().string(); }

// One mistake made in paper.yaml: the first `find` replaced by `replace` (the whole text when
// `find` is empty), and the message that loading the result must produce. In `message`, {at}
// stands for "FILE:LINE" of the edited file at the line where `replace` starts plus
// `line_offset`, and {dir} for the corpus folder's absolute path.
struct ScenarioEdit {
  const char* name;
  const char* find;
  const char* replace;
  int line_offset;
  const char* message;
};

const ScenarioEdit kScenarioEdits[] = {
    {"broken_mjcf", "scene: ../../models/scene.xml", "scene: {dir}/broken_scene.xml", 0,
     "{dir}/broken_scene.xml:4: expected well-formed XML, found: XML_ERROR_MISMATCHED_ELEMENT"},
    {"duplicate_point", "{name: P8,  xy:", "{name: P7,  xy:", 0,
     "{at}:14: expected a unique point name or alias, found 'P7' again"},
    {"event_after_T", "{at: 1, set_target: P5}", "{at: 12, set_target: P5}", 0,
     "{at}:14: expected every event of S1c at a timestep in [1, T-1] = [1, 9], found an event at "
     "12"},
    {"event_unknown_point", "{at: 1, set_target: P5}", "{at: 1, set_target: P55}", 0,
     "{at}:29: expected a grid point (P1, P2/UO, P3/Int, P4/CO, P5, P6, P7, P8, P9, P10, P11, P12, "
     "P13, P14, P15) for cases[2].events[0].set_target, found 'P55'"},
    {"fault_probability_above_one",
     "\nseed: ", "\nfaults:\n  grasp_slip:\n    probability: 1.5\n\nseed: ", 2,
     "{at}:18: expected a number in [0, 1] for faults.grasp_slip.probability, found '1.5'"},
    {"fault_unknown_robot", "\nseed: ",
     "\nfaults:\n  disturbance:\n    probability: 0.1\n    robot: KUKA\n    joint_offset: 0.05\n\n"
     "seed: ",
     3,
     "{at}:12: expected a robot name (UR5e, COBOTTA) or nothing for faults.disturbance.robot, "
     "found 'KUKA'"},
    {"nan", "tolerance: 0.03", "tolerance: .nan", 0,
     "{at}:14: expected a finite number for grid.tolerance, found '.nan'"},
    {"negative_tolerance", "tolerance: 0.03", "tolerance: -0.01", 0,
     "{at}:14: expected a number in (0, 1000] for grid.tolerance, found '-0.01'"},
    {"not_a_mapping", "", "- just\n- a list\n", 0,
     "{at}:1: expected a map at the top level, found a list"},
    {"reach_unknown_point", "reach: [P1, UO, Int, P6,", "reach: [P1, UO, Int, P66,", 0,
     "{at}:26: expected a grid point (P1, P2/UO, P3/Int, P4/CO, P5, P6, P7, P8, P9, P10, P11, P12, "
     "P13, P14, P15) for robots[0].reach[3], found 'P66'"},
    {"unknown_key", "\nscene: ", "\ncolour: blue\nscene: ", 0,
     "{at}:1: expected one of format, extends, name, description, scene, grid, robots, objects, "
     "cases, agent, faults, unmodelled, observer, seed in the scenario, found unknown key "
     "'colour'"},
    {"wrong_type", "tolerance: 0.03", "tolerance: three", 0,
     "{at}:14: expected a number for grid.tolerance, found 'three'"},
    {"zero_T", "    T: 10", "    T: 0", 0,
     "{at}:8: expected an integer in [1, 1048576] for cases[0].T, found '0'"},
};

// The edited text of `edit` and the 1-based line of its mistake.
struct EditedScenario {
  std::string text;
  int line = 1;
};

EditedScenario Apply(const ScenarioEdit& edit, const std::string& paper) {
  const std::string replace = ReplaceAll(edit.replace, "{dir}", CorpusDir());
  const std::size_t at = *edit.find == '\0' ? 0 : paper.find(edit.find);
  EXPECT_NE(at, std::string::npos) << edit.name << ": paper.yaml no longer holds " << edit.find;
  if (at == std::string::npos) return {paper, 1};
  EditedScenario edited;
  edited.text = *edit.find == '\0'
                    ? replace
                    : std::string(paper).replace(at, std::strlen(edit.find), replace);
  const std::size_t start = at + (replace.front() == '\n' ? 1 : 0);
  edited.line =
      1 + static_cast<int>(std::count(edited.text.begin(), edited.text.begin() + start, '\n')) +
      edit.line_offset;
  return edited;
}

// Returns the message that loading the scenario file `file` (relative paths resolved against
// paper.yaml's folder) and the MJCF it names produces ("" if none).
std::string ScenarioMessage(const std::filesystem::path& file) {
  try {
    const scenarios::Scenario s =
        scenarios::ParseScenario(ReadFileText(file), file.string(),
                                 std::filesystem::absolute(kPaper.parent_path()).string());
    worlds::MujocoWorld world(s);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BadInputTest, EveryEditOfThePaperScenarioGetsItsMessage) {
  const std::string paper = ReadFileText(kPaper);
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "ecaif_bad";
  std::filesystem::create_directories(dir);
  for (const ScenarioEdit& edit : kScenarioEdits) {
    const EditedScenario edited = Apply(edit, paper);
    const std::filesystem::path file = dir / ("scenario_" + std::string(edit.name) + ".yaml");
    WriteFileAtomically(file, edited.text);
    const std::string expected = ReplaceAll(ReplaceAll(edit.message, "{dir}", CorpusDir()), "{at}",
                                            file.string() + ":" + std::to_string(edited.line));
    const std::string message = ScenarioMessage(file);
    EXPECT_EQ(message, expected) << edit.name;
    EXPECT_EQ(message.find('\n'), std::string::npos) << edit.name << ": not one line";
  }
}

// Returns the expected message of `input`, with {dir} replaced.
std::string Expected(const std::filesystem::path& input) {
  std::ifstream in(std::filesystem::path(input).replace_extension(".expected"));
  std::string line;
  std::getline(in, line);
  return ReplaceAll(line, "{dir}", CorpusDir());
}

// Returns the message that loading `input` with the loader for its kind produces ("" if none).
std::string Message(const std::filesystem::path& input) {
  const std::string name = input.filename().string();
  try {
    if (name.rfind("model_", 0) == 0) {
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
    const std::filesystem::path& input = entry.path();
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
  EXPECT_EQ(files, 10);
}

}  // namespace
}  // namespace ecaif::bench
