// A joint-space trajectory: the value passed from the solver (level 3) to the simulator.
#pragma once

#include <vector>

namespace mops {

/// `steps` configurations of `dofs` joints, `dt` seconds apart, stored row-major in `q`.
struct Trajectory {
  int steps = 0;
  int dofs = 0;
  double dt = 0.1;
  std::vector<double> q;

  bool empty() const { return steps == 0; }
  const double* row(int t) const { return q.data() + static_cast<long>(t) * dofs; }
  double* row(int t) { return q.data() + static_cast<long>(t) * dofs; }
};

}  // namespace mops
