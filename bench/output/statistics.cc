#include "bench/output/statistics.h"

#include <algorithm>
#include <cmath>

namespace ecaif::bench {

Proportion WilsonInterval(int successes, int runs, double z) {
  Proportion p;
  if (runs <= 0) return p;
  const double n = runs;
  p.rate = successes / n;
  const double z2 = z * z;
  const double centre = (p.rate + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p.rate * (1 - p.rate) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  // the interval closes exactly on 0 with no success and on 1 with no failure (centre - half
  // would otherwise leave rounding residue like 3.5e-18)
  p.low = successes <= 0 ? 0.0 : std::max(0.0, centre - half);
  p.high = successes >= runs ? 1.0 : std::min(1.0, centre + half);
  return p;
}

}  // namespace ecaif::bench
