#pragma once

// Statistics of success rates.

namespace ecaif::bench {

// A proportion with its confidence interval, all in [0, 1].
struct Proportion {
  double rate = 0.0;
  double low = 0.0;
  double high = 1.0;
};

// Returns successes / runs with the Wilson score interval at normal quantile `z` (1.96: 95%).
// With runs == 0 the rate is 0 and the interval is [0, 1]; with no success the low end is exactly
// 0, with no failure the high end exactly 1. Precondition: 0 <= successes <= runs.
Proportion WilsonInterval(int successes, int runs, double z = 1.959963984540054);

}  // namespace ecaif::bench
