// The drawing domain's geometry and task costs (shared/reference/mops-reference.md §1, §2):
// the tilted whiteboard, the top camera, and the star / pentagon / hash costs over the strokes as
// the camera sees them (start point and vector in pixels).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "mops/robot_model.hpp"
#include "mops/scene.hpp"
#include "mops/task.hpp"

namespace mops::draw {

/// The whiteboard: 0.64 x 0.48 x 0.005 m, centre (0, 0.4, 0.957476), tilted 40° about world x.
/// Board coordinates (x, y) in [0, 0.64] x [0, 0.48] have their origin at the lower-left corner.
struct Board {
  Pose pose = PoseFromXyzRpy({0.0, 0.4, 0.957476}, {40.0 * 3.14159265358979323846 / 180.0, 0.0, 0.0});
  double width = 0.64;
  double height = 0.48;
  double thickness = 0.005;

  /// The world point `above` metres over the drawing surface at board coordinates (x, y). The
  /// reference projects strokes 1 mm above the surface.
  Eigen::Vector3d SurfacePoint(double x, double y, double above = 0.001) const;
  /// Board coordinates of a world point (its projection along the normal).
  Eigen::Vector2d BoardCoordinates(const Eigen::Vector3d& world) const;
  /// Strictly inside (the reference's bounds check: 0 < x < width, 0 < y < height).
  bool Inside(double x, double y) const { return x > 0 && x < width && y > 0 && y < height; }
  Eigen::Vector3d Normal() const { return pose.R.col(2); }
};

/// The reference's top camera: at (0, 0.45, 1.5), rotated 180° about x (looking straight down),
/// 640 x 360, fx = fy = 322.2, cx = 320, cy = 180.
CameraModel TopCamera();

/// A stroke as the camera sees it: where it starts and where it goes, in pixels.
struct Stroke {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d vector = Eigen::Vector2d::Zero();
};

/// The reference's early-exit constants.
inline constexpr double kWrongCount = 123456789.0;
inline constexpr double kInfeasible = 1e10;
inline constexpr double kSizePenalty = 700.0;

/// The drawing tasks' maximum error M of the paper's normalised performance 1 - log(1+e)/log(1+M)
/// (the paper never gives M). Chosen so the figures discriminate: a success (e <= 1) scores >= 0.905
/// (needs M > 1023), the untuned programs of the shipped CaP transcripts (star e = 42.4, pentagon
/// 88.2) score 0.49 and 0.39; the wrong-count and infeasible constants clamp to 0. No one scale
/// can also put hash's untuned program (e = 7.6, 0.71 here) below 0.6, which needs M < 215: that
/// program is within a factor 8 of the target. With M = kWrongCount (before) an untuned guess
/// scored 0.80 and a success 0.96.
inline constexpr double kFigureMaxError = 1500.0;

/// Star (10 lines; the ideal outer/inner radius ratio is 2): connectivity, outer and inner radius
/// consistency (the ratio term added into the outer one), angular spacing, size (< 35 px).
CostReport StarCost(const std::vector<Stroke>& strokes);
/// Pentagon (5 lines): connectivity, side length, radius, interior angle, angular spacing, closure,
/// size (< 30 px).
CostReport PentagonCost(const std::vector<Stroke>& strokes);
/// Hash (4 lines, 2 horizontal + 2 vertical): straightness, parallelism, perpendicularity, spacing,
/// intersection, length consistency and balance, size (< 75 px). The parallelism term wraps angles
/// modulo pi; `reference_compat` reproduces the reference's unwrapped difference (§2.3).
CostReport HashCost(const std::vector<Stroke>& strokes, bool reference_compat = false);

}  // namespace mops::draw
