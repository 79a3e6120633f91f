// Built-in test objectives, so optimisers can be exercised without a robot.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mops {

/// "sphere", "ellipsoid", "rosenbrock", "rastrigin".
const std::vector<std::string>& TestFunctionNames();

/// Value of test function `name` at x (every one has its minimum 0: at 0, or at 1 for
/// Rosenbrock). Throws UsageError for an unknown name.
///   sphere      Σ x_i²
///   ellipsoid   Σ 10^(6 i/(n−1)) x_i²          (condition number 1e6)
///   rosenbrock  Σ 100 (x_{i+1} − x_i²)² + (1 − x_i)²
///   rastrigin   10 n + Σ (x_i² − 10 cos 2π x_i)
double EvaluateTestFunction(std::string_view name, const double* x, int n);

}  // namespace mops
