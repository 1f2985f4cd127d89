#pragma once

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

namespace ecaif::sim::testing {

// MuJoCo model and data owned with their deleters.
using ModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;
using DataPtr = std::unique_ptr<mjData, void (*)(mjData*)>;

// Warnings MuJoCo reported since the fixture's SetUp (test-only state).
inline std::vector<std::string>& MujocoWarnings() {
  static std::vector<std::string> warnings;
  return warnings;
}

// A fixture that installs MuJoCo's error and warning hooks and fails the test on any warning;
// a MuJoCo error aborts the test binary with the message (it cannot be thrown through C).
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    MujocoWarnings().clear();
    mju_user_warning = [](const char* msg) { MujocoWarnings().emplace_back(msg); };
    mju_user_error = [](const char* msg) {
      std::fprintf(stderr, "MuJoCo error: %s\n", msg);
      std::abort();
    };
  }

  void TearDown() override {
    for (const std::string& w : MujocoWarnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
    mju_user_warning = nullptr;
    mju_user_error = nullptr;
  }

  // Loads an MJCF file given relative to the repository root; fails the test if it does not load.
  static ModelPtr Load(const std::string& relative_path) {
    const std::string path = std::string(ECAIF_SOURCE_DIR) + "/" + relative_path;
    char error[1000] = "";
    ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)), mj_deleteModel);
    EXPECT_NE(model, nullptr) << path << ": " << error;
    return model;
  }

  // Makes data for `model`, after mj_forward at qpos0.
  static DataPtr MakeData(const mjModel& model) {
    DataPtr data(mj_makeData(&model), mj_deleteData);
    mj_forward(&model, data.get());
    return data;
  }
};

}  // namespace ecaif::sim::testing
