#include "mops/test_functions.hpp"

#include <cmath>
#include <numbers>

#include "mops/error.hpp"
#include "mops/suggest.hpp"

namespace mops {

const std::vector<std::string>& TestFunctionNames() {
  static const std::vector<std::string> names = {"sphere", "ellipsoid", "rosenbrock", "rastrigin"};
  return names;
}

double EvaluateTestFunction(std::string_view name, const double* x, int n) {
  double f = 0;
  if (name == "sphere") {
    for (int i = 0; i < n; ++i) f += x[i] * x[i];
  } else if (name == "ellipsoid") {
    for (int i = 0; i < n; ++i) {
      const double w = n > 1 ? std::pow(1e6, static_cast<double>(i) / (n - 1)) : 1.0;
      f += w * x[i] * x[i];
    }
  } else if (name == "rosenbrock") {
    for (int i = 0; i + 1 < n; ++i) {
      const double a = x[i + 1] - x[i] * x[i];
      const double b = 1.0 - x[i];
      f += 100.0 * a * a + b * b;
    }
  } else if (name == "rastrigin") {
    f = 10.0 * n;
    for (int i = 0; i < n; ++i) f += x[i] * x[i] - 10.0 * std::cos(2.0 * std::numbers::pi * x[i]);
  } else {
    throw UsageError("unknown test function '" + std::string(name) + "'; available: " + JoinNames(TestFunctionNames()) +
                     "." + DidYouMean(name, TestFunctionNames()));
  }
  return f;
}

}  // namespace mops
