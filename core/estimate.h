// A number the program prints: its value, the standard error of its noise, the estimated bias
// (non-zero only for density estimation) and a bound on the absolute error at the run's
// confidence (solver.confidence, 95 % by default). See core/replicate_stats.h for how each is
// obtained.
#pragma once

#include <limits>

namespace lg {

struct estimate {
  double value = 0.0;
  double stderr_ = 0.0;
  double bias = 0.0;
  double error = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace lg
