// The trajectory problems solver plugins are measured and compared on (`mops bench solver`,
// benchmarks/), all on the Panda of assets/robots/panda at the reference's base pose:
//   keyframes  T steps (default 40): two keyframe position + orientation equalities (at T/2 and T),
//              zero velocity there, joint limits and keep-above-table inequalities every step
//   push       2 phases x 32 steps: reach the start point, then a straight line 5 cm above the
//              table (the reference's push_motion), palm-table distance >= 1 cm throughout
//   stroke     one draw_line-like stroke: touch down on a board tilted 40°, then a straight line on
//              its surface (pen tip on the plane, off-line deviation projected out)
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mops/robot_model.hpp"
#include "mops/trajectory_problem.hpp"

namespace mops {

/// Path of a file under the project's assets: $MOPS_ASSETS_DIR, else <prefix>/share/mops/assets
/// next to the framework library, else the source tree's assets/.
std::filesystem::path AssetPath(const std::string& relative);

/// The Panda of assets/robots/panda/panda.urdf with its fingers held at 0.01 m (7 joints).
std::shared_ptr<const RobotModel> LoadPanda();

/// The reference's base pose (0, -0.2, 0.65), rotated +90° about z, and home configuration.
Pose PandaBase();
Eigen::VectorXd PandaHome();

const std::vector<std::string>& BenchmarkProblemNames();
/// Builds a benchmark problem; `steps` <= 0 means its default. Throws UsageError for an unknown name.
TrajectoryProblem MakeBenchmarkProblem(const std::string& name, int steps = 0);

}  // namespace mops
