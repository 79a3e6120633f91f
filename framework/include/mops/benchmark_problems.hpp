// The trajectory problems solver plugins are measured and compared on (`mops bench solver`,
// benchmarks/), all on the Panda of assets/robots/panda at the reference's base pose:
//   keyframes  T steps (default 40): two keyframe position + orientation equalities (at T/2 and T),
//              zero velocity there, joint limits and keep-above-table inequalities every step
//   push       2 phases x 32 steps: reach the start point, then a straight line 5 cm above the
//              table (the reference's push_motion), palm-table distance >= 1 cm throughout
//   surface_line  touch down on a plane tilted 40° (where the drawing domain's whiteboard is), then
//              a straight line on it (a tool point on the plane, off-line deviation projected out)
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mops/panda.hpp"
#include "mops/robot_model.hpp"
#include "mops/trajectory_problem.hpp"

namespace mops {

const std::vector<std::string>& BenchmarkProblemNames();
/// Builds a benchmark problem; `steps` <= 0 means its default. Throws UsageError for an unknown name.
TrajectoryProblem MakeBenchmarkProblem(const std::string& name, int steps = 0);

}  // namespace mops
