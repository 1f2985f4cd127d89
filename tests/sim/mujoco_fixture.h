#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/simulation.h"

namespace ecaif::sim {

// Test fixture that fails the test on any MuJoCo warning or error recorded while it ran
// (MuJoCo's test/fixture.h): the handlers are installed before the test body loads anything.
class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    TakeMujocoMessages();
  }
  void TearDown() override {
    for (const std::string& message : TakeMujocoMessages()) {
      ADD_FAILURE() << "MuJoCo reported: " << message;
    }
  }
};

// Path of a file of the repository, from the repository root (tests run there).
inline std::string RepoPath(const std::string& relative) {
  return std::string(ECAIF_SOURCE_DIR) + "/" + relative;
}

}  // namespace ecaif::sim
