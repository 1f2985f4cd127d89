// The representatives of the outcome classes (core/layout/exchangeable_classes.cc): the classes
// of values whose slices of the belief are equal name the first of them, and a one-ulp
// difference in one state's probability splits them.

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/component_layout.h"
#include "core/layout/info_gain_paths.h"
#include "core/maths.h"
#include "tests/core/layout/class_test_models.h"
#include "tests/core/layout/reference_outcome_classes.h"

namespace ecaif::core::layout_internal {
namespace {

TEST(ExchangeableClassesTest, ClassesOfEqualSlicesShareARepresentative) {
  // a product belief over 4 x 3 values: component 0 gives values 1, 2 and 3 one probability
  // (value 0 has no mass, so it is in the other class), component 1 values 0 and 2
  const std::vector<int> sizes = {4, 3};
  GenerativeModel model = test::NoisyModel(sizes, {0.05, 0.1});
  model.layout = MakeComponentLayout(model, sizes);
  const ComponentLayout& layout = *model.layout;
  const std::vector<double> first = {0.0, 0.2, 0.2, 0.2};
  const std::vector<double> second = {0.3, 0.4, 0.3};
  JointSupport joint;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double q = first[static_cast<std::size_t>(i)] * second[static_cast<std::size_t>(j)];
      if (q != 0.0) joint.emplace_back(i * 3 + j, q);
    }
  }
  const double threshold = InfoGainThreshold();
  OutcomeClasses classes;
  ASSERT_EQ(CountOutcomeClasses(layout, joint, threshold, classes), 16.0);
  ClassRepresentatives representatives;
  FindClassRepresentatives(layout, joint, threshold, classes, representatives);
  // classes of component 0: values 1, 2, 3, then the other class; of component 1: 0, 1, 2
  EXPECT_EQ(representatives.of[0], (std::vector<int>{0, 0, 0, 3}));
  EXPECT_EQ(representatives.of[1], (std::vector<int>{0, 1, 0, 3}));
  std::size_t logs = 0;
  const double grouped =
      ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, &representatives, &logs);
  EXPECT_EQ(grouped, test::ReferenceClassNegativeEntropy(layout, joint, threshold, classes));
  // one logarithm per product of groups: {1, 2, 3} or other, times {0, 2}, {1} or other
  EXPECT_EQ(logs, 2u * 3u);
  // state 11 (values 3 and 2) one ulp up: value 3 and value 2 lose their representatives
  for (auto& entry : joint) {
    if (entry.first == 11) {
      entry.second = std::nextafter(entry.second, std::numeric_limits<double>::infinity());
    }
  }
  ASSERT_EQ(CountOutcomeClasses(layout, joint, threshold, classes), 16.0);
  FindClassRepresentatives(layout, joint, threshold, classes, representatives);
  EXPECT_EQ(representatives.of[0], (std::vector<int>{0, 0, 2, 3}));
  EXPECT_EQ(representatives.of[1], (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(ClassOutcomeNegativeEntropy(layout, joint, threshold, classes, &representatives),
            test::ReferenceClassNegativeEntropy(layout, joint, threshold, classes));
}

}  // namespace
}  // namespace ecaif::core::layout_internal
