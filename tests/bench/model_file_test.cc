// The model-file reader and `ecaif infer`: the fixture format as it is, and one clear error per
// kind of bad file.

#include "io/model_file.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "bench/cli/infer_command.h"

namespace ecaif::bench {
namespace {

using io::LoadModelFile;
using io::ModelFile;
using io::ModelFileError;
using io::ParseModelFile;

// A valid one-factor model file: 2 states, 2 observations, 2 controls, one step.
std::string ValidFile() {
  return R"({"format": "ecaif-aif-fixture/1", "name": "tiny",
    "model": {"A": [{"shape": [2, 2], "data": [0.9, 0.2, 0.1, 0.8]}],
              "B": [{"shape": [2, 2, 2], "nonzeros": [[0, 0, 0, 1.0], [1, 1, 0, 1.0], [1, 0, 1, 1.0], [0, 1, 1, 1.0]]}],
              "C": [[0.0, 2.0]], "D": [[0.5, 0.5]], "E": null},
    "agent": {"policy_len": 2},
    "steps": [{"obs": [0]}, {"obs": [1]}]})";
}

// Returns the message of the ModelFileError that parsing `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseModelFile(text, "bad.json");
  } catch (const ModelFileError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ModelFileTest, ReadsDenseAndSparseArrays) {
  const ModelFile file = ParseModelFile(ValidFile(), "tiny.json");
  EXPECT_EQ(file.model.num_states, std::vector<int>{2});
  EXPECT_EQ(file.model.num_obs, std::vector<int>{2});
  ASSERT_EQ(file.model.B[0].size(), 2u);
  EXPECT_EQ(file.model.B[0][1].coeff(1, 0), 1.0);  // B[s'=1, s=0, u=1]
  EXPECT_EQ(file.model.A[0].coeff(1, 0), 0.1);     // A[o=1, s=0]
  EXPECT_EQ(file.options.planner.policy_len, 2);
  EXPECT_EQ(file.steps.size(), 2u);
}

TEST(ModelFileTest, NamesTheFileThePlaceAndWhatWasExpected) {
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "0.1, 0.8]", "0.1]")),
            "bad.json: model.A[0].data: expected 4 entries for shape [2,2], found 3");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "[0.5, 0.5]", "[0.7, 0.5]")),
            "bad.json: model.D[0]: sums to 1.2, expected 1 (within 1e-06)");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "0.9, 0.2", "0.9, 0.3")),
            "bad.json: model.A[0]: column 1 sums to 1.1, expected 1 (within 1e-06)");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "[1, 0, 1, 1.0]", "[2, 0, 1, 1.0]")),
            "bad.json: model.B[0].nonzeros[2][0]: expected an index in 0..1, found 2");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "{\"obs\": [1]}", "{\"obs\": [5]}")),
            "bad.json: steps[1].obs: observation: modality 0 is 5, expected 0..1 or missing");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"policy_len\": 2", "\"policy_len\": 0")),
            "bad.json: agent.policy_len: expected >= 1, found 0");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "ecaif-aif-fixture/1", "other")),
            "bad.json: format: expected \"ecaif-aif-fixture/1\", found \"other\"");
  EXPECT_EQ(
      ErrorOf(Replace(ValidFile(), "0.9, 0.2", "0.9E999, 0.2"))
          .rfind("bad.json: not valid JSON ([json.exception.out_of_range.406] number overflow", 0),
      0u);
  const std::string syntax =
      ErrorOf(Replace(ValidFile(), "\"name\": \"tiny\",", "\"name\": \"tiny\",,"));
  EXPECT_EQ(syntax.rfind("bad.json:1:", 0), 0u) << syntax;
  EXPECT_NE(syntax.find("not valid JSON"), std::string::npos) << syntax;
}

TEST(ModelFileTest, FuzzerFindingsAreRejectedWithAnError) {
  int findings = 0;
  for (const auto& entry : std::filesystem::directory_iterator("tests/testdata/fuzz")) {
    if (entry.path().filename().string().rfind("model_file_", 0) != 0) continue;
    ++findings;
    EXPECT_THROW(LoadModelFile(entry.path()), ModelFileError) << entry.path();
  }
  EXPECT_GE(findings, 1);
}

TEST(ModelFileTest, InferPrintsTheFixtureFieldsForEveryStep) {
  const ModelFile file = ParseModelFile(ValidFile(), "tiny.json");
  InferRequest request;
  const nlohmann::json out = RunInfer(file, request);
  ASSERT_EQ(out["steps"].size(), 2u);
  for (const char* key :
       {"qs", "G", "q_pi", "action_marginals", "action_probabilities", "action"}) {
    EXPECT_TRUE(out["steps"][0].contains(key)) << key;
  }
  EXPECT_EQ(out["num_policies"], 4);
  // the planners agree on the printed results
  request.planner = core::PlannerKind::kEnumerate;
  const nlohmann::json reference = RunInfer(file, request);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(out["steps"][k]["action"], reference["steps"][k]["action"]);
    for (std::size_t p = 0; p < 4; ++p) {
      EXPECT_NEAR(out["steps"][k]["q_pi"][p].get<double>(),
                  reference["steps"][k]["q_pi"][p].get<double>(), 1e-12);
    }
  }
}

TEST(ModelFileTest, ReadsTheSophisticatedInferenceKeys) {
  const ModelFile plain = ParseModelFile(ValidFile(), "tiny.json");
  EXPECT_EQ(plain.options.planner.kind, core::PlannerKind::kTree);
  const std::string si = Replace(ValidFile(), R"("policy_len": 2)",
                                 R"("policy_len": 1, "sophisticated": true, "si_horizon": 4,
                                    "si_policy_prune_threshold": 0.1,
                                    "si_state_prune_threshold": 0.2,
                                    "si_prune_penalty": 100, "si_window": 8)");
  const ModelFile file = ParseModelFile(si, "si.json");
  EXPECT_EQ(file.options.planner.kind, core::PlannerKind::kSophisticatedPymdp);
  EXPECT_EQ(file.options.planner.si.horizon, 4);
  EXPECT_EQ(file.options.planner.si.policy_prune_threshold, 0.1);
  EXPECT_EQ(file.options.planner.si.state_prune_threshold, 0.2);
  EXPECT_EQ(file.options.planner.si.prune_penalty, 100.0);
  EXPECT_EQ(file.options.planner.si.window, 8.0);

  EXPECT_EQ(ErrorOf(Replace(ValidFile(), R"("policy_len": 2)",
                            R"("policy_len": 2, "sophisticated": true)")),
            "bad.json: agent.policy_len: expected 1 with agent.sophisticated (the search plans "
            "one action per step to a depth of agent.si_horizon), found 2");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), R"("policy_len": 2)",
                            R"("policy_len": 1, "si_state_prune_threshold": 1.5)")),
            "bad.json: agent.si_state_prune_threshold: expected a value in [0, 1], found 1.5");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), R"("policy_len": 2)", R"("si_horizon": 0)")),
            "bad.json: agent.si_horizon: expected >= 1, found 0");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), R"("policy_len": 2)", R"("sophisticated": 1)")),
            "bad.json: agent.sophisticated: expected true or false, found 1");

  // inductive planning: model.H becomes its backwards induction, ii_depth rows per factor
  const ModelFile inductive = ParseModelFile(
      Replace(Replace(si, R"("E": null)", R"("E": null, "H": [[0.0, 1.0]])"), R"("si_window": 8)",
              R"("si_window": 8, "ii_depth": 3, "ii_threshold": 0.5)"),
      "inductive.json");
  ASSERT_EQ(inductive.options.planner.si.inductive.size(), 1u);
  EXPECT_EQ(inductive.options.planner.si.inductive[0].rows(), 3);
  EXPECT_EQ(inductive.options.planner.si.inductive[0](0, 1), 1.0);
  EXPECT_TRUE(file.options.planner.si.inductive.empty());
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), R"("E": null)", R"("E": null, "H": [[1.0]])")),
            "bad.json: model.H[0]: expected 2 entries, found 1");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), R"("policy_len": 2)", R"("ii_depth": 0)")),
            "bad.json: agent.ii_depth: expected >= 1, found 0");
}

TEST(ModelFileTest, InferRunsTheSophisticatedFixturesAsPymdpDid) {
  const ModelFile file = LoadModelFile("tests/testdata/pymdp/si_tmaze_H3.json");
  InferRequest request;
  const nlohmann::json out = RunInfer(file, request);
  EXPECT_EQ(out["planner"], "si_pymdp");
  ASSERT_EQ(out["steps"].size(), file.steps.size());
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    EXPECT_EQ(out["steps"][k]["action"].get<std::vector<int>>(), *file.steps[k].action);
    for (Eigen::Index p = 0; p < file.steps[k].q_pi->size(); ++p) {
      EXPECT_NEAR(out["steps"][k]["q_pi"][static_cast<std::size_t>(p)].get<double>(),
                  (*file.steps[k].q_pi)[p], 1e-9);
    }
  }
  // --planner overrides the file: the search in depth, or the classic planner at policy_len 1
  request.planner = core::PlannerKind::kSophisticated;
  EXPECT_EQ(RunInfer(file, request)["planner"], "si");
  request.planner = core::PlannerKind::kTree;
  EXPECT_EQ(RunInfer(file, request)["planner"], "tree");
}

TEST(InferCommandTest, BadFileExitsWithTwoAndOneLine) {
  const std::string bad = testing::TempDir() + "/ecaif_bad_model.json";
  std::ofstream(bad) << Replace(ValidFile(), "[0.5, 0.5]", "[0.7, 0.5]");
  const std::string command =
      std::string(ECAIF_BINARY_DIR) + "/bin/ecaif infer " + bad + " > /dev/null 2> " + bad + ".err";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream err(bad + ".err");
  std::string line;
  std::getline(err, line);
  EXPECT_EQ(line, "ecaif infer: " + bad + ": model.D[0]: sums to 1.2, expected 1 (within 1e-06)");
}

TEST(InferCommandTest, MissingFileExitsWithTwo) {
  const std::string command =
      std::string(ECAIF_BINARY_DIR) + "/bin/ecaif infer /nonexistent/model.json > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace ecaif::bench
