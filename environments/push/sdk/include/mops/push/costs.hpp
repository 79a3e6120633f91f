// The pushing tasks' costs (shared/reference/mops-reference.md §4), as functions of the final
// poses: each returns the total and its named terms.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "mops/task.hpp"

namespace mops::push {

/// 1000 C_rad + C_neigh: C_rad = sum (radius - |p_i - c|)^2 around the centroid c, C_neigh =
/// sum (radius - nearest-neighbour distance)^2 (§4.1).
CostReport CircleCost(const std::vector<Eigen::Vector2d>& p, double radius = 0.2);

enum class LineFit {
  kPrincipal,  ///< total least squares: residuals perpendicular to the principal direction (a vertical line is fine)
  kOls,        ///< the reference's y = m x + b with vertical residuals (degenerate for a vertical line)
};

/// 1e4 C_fit + 1e2 C_space: C_fit = mean squared residual of the fitted line, C_space = variance of
/// the distances between consecutive points projected on it (§4.2).
CostReport LineCost(const std::vector<Eigen::Vector2d>& p, LineFit fit = LineFit::kPrincipal);

/// The inputs of the wall task's cost (§4.3, the paper's eq. 5–9).
struct WallState {
  Eigen::Vector3d block, target, gripper, wall, initial;
};
/// 2 C_pos + 0.01 C_wall + 0.01 C_init + 0.7 C_endeff + 0.2 C_endeff_wall. C_endeff = (4 |p_b - p_g|)^2
/// as the paper writes it; `reference_compat` keeps the reference's |p_b - 4 p_g|^2.
CostReport WallCost(const WallState& s, bool reference_compat = false);

}  // namespace mops::push
