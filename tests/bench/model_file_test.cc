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

TEST(ModelFileTest, UnknownKeysAreRefusedWithThePathAndTheNearestKnownKey) {
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"policy_len\": 2", "\"polcy_len\": 3")),
            "bad.json: agent.polcy_len: unknown key (did you mean policy_len?)");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"E\": null", "\"E\": null, \"pd\": [[1, 1]]")),
            "bad.json: model.pd: unknown key (did you mean pD?)");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"shape\": [2, 2], \"data\"",
                            "\"shape\": [2, 2], \"nonzero\": [], \"data\"")),
            "bad.json: model.A[0].nonzero: unknown key (did you mean nonzeros?)");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "{\"obs\": [1]}", "{\"obs\": [1], \"new_trail\": true}")),
            "bad.json: steps[1].new_trail: unknown key (did you mean new_trial?)");
  EXPECT_EQ(
      ErrorOf(Replace(ValidFile(), "\"name\": \"tiny\",", "\"name\": \"tiny\", \"step\": [],")),
      "bad.json: step: unknown key (did you mean steps?)");
  // sophisticated inference's keys are known (its own tests check their values), and a
  // misspelt one is refused like any other
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"policy_len\": 2", "\"si_horizon\": 2")), "");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"policy_len\": 2", "\"sophisticated\": false")), "");
  EXPECT_EQ(ErrorOf(Replace(ValidFile(), "\"policy_len\": 2", "\"si_horizn\": 2")),
            "bad.json: agent.si_horizn: unknown key (did you mean si_horizon?)");
}

// ValidFile() with Dirichlet concentrations of A, B and D and the learning options.
std::string LearningFile() {
  std::string text = Replace(ValidFile(), "\"E\": null",
                             "\"E\": null, \"pA\": [{\"shape\": [2, 2], \"data\": [9, 2, 1, 8]}], "
                             "\"pB\": [{\"shape\": [2, 2, 2], \"nonzeros\": [[0, 0, 0, 3], "
                             "[1, 1, 0, 3], [1, 0, 1, 2], [0, 1, 1, 2]]}], \"pD\": [[1, 1]]");
  text = Replace(text, "\"policy_len\": 2",
                 "\"policy_len\": 2, \"lr_pA\": 0.5, \"factors_to_learn\": [0], "
                 "\"modalities_to_learn\": \"all\", \"use_param_info_gain\": true");
  return Replace(text, "{\"obs\": [1]}", "{\"obs\": [1], \"new_trial\": true}");
}

TEST(ModelFileTest, ReadsConcentrationsAndLearningOptions) {
  const ModelFile file = ParseModelFile(LearningFile(), "learn.json");
  ASSERT_EQ(file.model.pA.size(), 1u);
  EXPECT_EQ(file.model.pA[0].coeff(1, 0), 1.0);  // pA[o=1, s=0]
  EXPECT_EQ(file.model.pB[0][1].coeff(1, 0), 2.0);
  EXPECT_EQ(file.model.pD[0], Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(file.options.learning.lr_pA, 0.5);
  EXPECT_EQ(file.options.learning.lr_pB, 1.0);
  EXPECT_EQ(file.options.learning.factors_to_learn, std::vector<int>{0});
  EXPECT_FALSE(file.options.learning.modalities_to_learn.has_value());
  EXPECT_TRUE(file.options.planner.use_param_info_gain);
  EXPECT_TRUE(file.steps[1].new_trial);
  EXPECT_FALSE(file.steps[0].new_trial);
  // concentrations that do not normalise to the model's arrays, or lie where B is 0
  EXPECT_EQ(ErrorOf(Replace(LearningFile(), "\"pD\": [[1, 1]]", "\"pD\": [[1, 2]]")),
            "bad.json: model.D[0]: entry 0 is 0.5, expected 0.333333 (pD[0] normalised, within "
            "1e-06)");
  EXPECT_EQ(ErrorOf(Replace(LearningFile(), "[0, 1, 1, 2]]", "[0, 1, 1, 2], [1, 0, 0, 1]]")),
            "bad.json: model.pB[0]: concentrations: entry (1, 0) is 1 where the array stores no "
            "entry, expected 0 (B[0][:, :, 0] is 0 there: concentrations are stored where "
            "B[0][:, :, 0] is nonzero)");
  EXPECT_EQ(
      ErrorOf(Replace(LearningFile(), "\"factors_to_learn\": [0]", "\"factors_to_learn\": [1]")),
      "bad.json: agent.factors_to_learn: expected factor indices in 0..0, found 1");
  EXPECT_EQ(ErrorOf(Replace(LearningFile(), "\"lr_pA\": 0.5", "\"lr_pA\": -0.5")),
            "bad.json: agent.lr_pA: expected a rate >= 0, found -0.5");
  EXPECT_EQ(ErrorOf(Replace(LearningFile(), "\"modalities_to_learn\": \"all\"",
                            "\"modalities_to_learn\": \"some\"")),
            "bad.json: agent.modalities_to_learn: expected \"all\" or a list of modality indices, "
            "found \"some\"");
  EXPECT_EQ(ErrorOf(Replace(LearningFile(), "\"pD\": [[1, 1]]", "\"pD\": [[1, 1, 1]]")),
            "bad.json: model.pD[0]: has 3 entries, expected 2");
}

TEST(ModelFileTest, InferPrintsTheConcentrationsOfALearningFile) {
  const ModelFile file = ParseModelFile(LearningFile(), "learn.json");
  const nlohmann::json out = RunInfer(file, InferRequest{});
  ASSERT_EQ(out["steps"].size(), 2u);
  const nlohmann::json& first = out["steps"][0];
  ASSERT_TRUE(first.contains("pA") && first.contains("pB"));
  EXPECT_FALSE(first.contains("pD"));
  EXPECT_FALSE(first.contains("new_trial"));
  // pA[o=0, s] grew by lr_pA * qs[s] (observation 0), read back as the reader reads arrays
  const std::vector<double> data = first["pA"][0]["data"];
  const std::vector<double> qs = first["qs"][0];
  EXPECT_DOUBLE_EQ(data[0], 9.0 + 0.5 * qs[0]);
  EXPECT_DOUBLE_EQ(data[1], 2.0 + 0.5 * qs[1]);
  EXPECT_EQ(data[2], 1.0);
  const nlohmann::json& second = out["steps"][1];
  EXPECT_TRUE(second["new_trial"].get<bool>());
  const std::vector<double> pD = second["pD"][0];
  EXPECT_DOUBLE_EQ(pD[0], 1.0 + qs[0]);
  // the printed concentrations are a valid model file's
  nlohmann::json again = nlohmann::json::parse(LearningFile());
  again["model"]["pA"] = second["pA"];
  again["model"]["A"] = second["pA"];
  std::vector<double> a = again["model"]["A"][0]["data"];
  for (std::size_t col = 0; col < 2; ++col) {
    const double total = a[col] + a[2 + col];
    a[col] /= total;
    a[2 + col] /= total;
  }
  again["model"]["A"][0]["data"] = a;
  EXPECT_NO_THROW(ParseModelFile(again.dump(), "again.json"));
}

TEST(ModelFileTest, ALearningLoopOtherThanTheOneEcaifRunsIsRefused) {
  const std::string loop =
      R"json("learning_loop": {"step": ["infer_states(obs)", "update_A(obs) if model.pA",
      "update_B(qs_prev) if model.pB, from the second step of a trial on", "infer_policies()",
      "sample_action()"], "new_trial": ["update_D(qs_first) if model.pD", "reset()"]}, "steps")json";
  const std::string with_loop = Replace(LearningFile(), "\"steps\"", loop);
  EXPECT_TRUE(ParseModelFile(with_loop, "loop.json").learning_loop);
  EXPECT_EQ(ErrorOf(Replace(with_loop, "\"reset()\"", "\"reset(init_qs)\"")),
            "bad.json: learning_loop.new_trial: expected [\"update_D(qs_first) if model.pD\","
            "\"reset()\"] (the loop ecaif runs), found [\"update_D(qs_first) if model.pD\","
            "\"reset(init_qs)\"]");
}

TEST(ModelFileTest, InferPrintsLargeConcentrationsSparseAsTheReaderReadsThem) {
  // the paper's model (3375 states, 20 controls) with pB = 4 B: 228 million entries, sparse
  nlohmann::json model_file;
  std::ifstream("tests/testdata/pymdp/world_ecaif_P5_L1.json") >> model_file;
  nlohmann::json pB = model_file["model"]["B"];
  for (nlohmann::json& entry : pB[0]["nonzeros"]) entry.back() = 4.0 * entry.back().get<double>();
  model_file["model"]["pB"] = pB;
  const ModelFile file = ParseModelFile(model_file.dump(), "world.json");
  const nlohmann::json out = RunInfer(file, InferRequest{});
  const nlohmann::json& printed = out["steps"][0]["pB"][0];
  EXPECT_EQ(printed["shape"], pB[0]["shape"]);
  ASSERT_TRUE(printed.contains("nonzeros"));
  EXPECT_FALSE(printed.contains("data"));
  // at the first step nothing is learned yet: the printed array is the file's, read back
  long stored = 0;
  for (const core::SparseMatrix& p : file.model.pB[0]) stored += p.nonZeros();
  EXPECT_EQ(static_cast<long>(printed["nonzeros"].size()), stored);
  model_file["model"]["pB"][0] = printed;
  const ModelFile again = ParseModelFile(model_file.dump(), "again.json");
  ASSERT_EQ(again.model.pB[0].size(), 20u);
  for (std::size_t u = 0; u < 20; ++u) {
    EXPECT_EQ(again.model.pB[0][u].nonZeros(), file.model.pB[0][u].nonZeros()) << u;
    EXPECT_EQ((again.model.pB[0][u] - file.model.pB[0][u]).norm(), 0.0) << u;
  }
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

TEST(ModelFileTest, InferCutsTheSearchInDepthOnAutoAndAsTold) {
  const ModelFile file = LoadModelFile("tests/testdata/pymdp/si_tmaze_H3.json");
  InferRequest request;
  EXPECT_EQ(RunInfer(file, request)["prune_mass"], 0.0);  // si_pymdp: exact, as pymdp
  request.planner = core::PlannerKind::kSophisticated;
  const nlohmann::json cut = RunInfer(file, request);
  EXPECT_EQ(cut["prune_mass"], core::kSearchTailMass);
  request.prune_mass = 0.0;
  const nlohmann::json exact = RunInfer(file, request);
  EXPECT_EQ(exact["prune_mass"], 0.0);
  // the T-maze's beliefs have no tails below 1e-3 to cut: the same decisions
  for (std::size_t k = 0; k < file.steps.size(); ++k) {
    EXPECT_EQ(cut["steps"][k]["action"], exact["steps"][k]["action"]) << k;
  }
  request.prune_mass = 0.5;
  EXPECT_EQ(RunInfer(file, request)["prune_mass"], 0.5);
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

TEST(InferCommandTest, UnknownKeyExitsWithTwoAndTheSuggestion) {
  const std::string bad = testing::TempDir() + "/ecaif_unknown_key.json";
  std::ofstream(bad) << Replace(ValidFile(), "\"policy_len\": 2", "\"polcy_len\": 3");
  const std::string command =
      std::string(ECAIF_BINARY_DIR) + "/bin/ecaif infer " + bad + " > /dev/null 2> " + bad + ".err";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream err(bad + ".err");
  std::string line;
  std::getline(err, line);
  EXPECT_EQ(line,
            "ecaif infer: " + bad + ": agent.polcy_len: unknown key (did you mean policy_len?)");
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
