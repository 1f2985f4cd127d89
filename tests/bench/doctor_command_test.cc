#include "bench/cli/doctor_command.h"

#include <gtest/gtest.h>

namespace ecaif::bench {
namespace {

TEST(DoctorTest, EveryCheckPassesOnThisMachine) {
  const std::vector<DoctorCheck> checks = RunDoctor("models/scene.xml");
  ASSERT_EQ(checks.size(), 6u);
  for (const DoctorCheck& check : checks)
    EXPECT_TRUE(check.ok) << check.name << ": " << check.detail;
  EXPECT_NE(checks[1].detail.find("MuJoCo 2.2"), std::string::npos) << checks[1].detail;
}

TEST(DoctorTest, AMissingSceneFailsItsChecksWithoutThrowing) {
  const std::vector<DoctorCheck> checks = RunDoctor("/nonexistent/scene.xml");
  ASSERT_EQ(checks.size(), 6u);
  EXPECT_FALSE(checks[2].ok);
  EXPECT_FALSE(checks[3].ok);
  EXPECT_TRUE(checks[4].ok);
}

}  // namespace
}  // namespace ecaif::bench
