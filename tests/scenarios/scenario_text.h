#pragma once

// The scenario texts and checks the scenario reader's tests share (scenario_test.cc,
// scenario_errors_test.cc): a small valid scenario, one-line replacements of it, and the
// message of the error that parsing a text throws.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/scenario.h"

namespace ecaif::scenarios {

// a small valid scenario; tests replace one line at a time to make it invalid
inline std::string Tiny() {
  return R"(format: ecaif-scenario/1
name: tiny
grid:
  tolerance: 0.03
  points:
    - {name: A, xy: [0, 0]}
    - {name: B, alias: Hb, xy: [1, 0]}
    - {name: C, xy: [2, 0]}
robots:
  - name: R1
    home: A
    reach: [B, A]
    postures:
      - {name: rest}
  - name: R2
    home: C
    reach: [B, C]
    postures:
      - {name: away}
      - {name: toward, face: B, keep_out: {R1: [B]}}
    posture: away
objects:
  - {name: box, start: A}
cases:
  - name: K1
    target: C
    events:
      - {at: 2, set_posture: {robot: R2, posture: toward}}
    T: 5
    success_tolerance: 0.02
)";
}

// `text` with its first occurrence of `from` replaced by `to` (a failed expectation, and `text`
// unchanged, when it has none)
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// the message of the ScenarioError that parsing `text` throws
inline std::string ErrorOf(const std::string& text,
                           const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(text, "t.yaml", "/base", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace ecaif::scenarios
