// KOMO-style trajectory problems: T steps of q in R^n, dt seconds apart, after a fixed prefix (the
// start configuration, repeated, so velocities and accelerations at the start are defined), and a
// list of objectives {time window, feature, type in {cost, eq, ineq}, scale, target, projection}.
// This is the constraint library that the environments' skills compile to.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mops/robot_model.hpp"
#include "mops/scene.hpp"
#include "mops/trajectory.hpp"

namespace mops {

/// A differentiable function of the order + 1 consecutive configurations q_{t-order} … q_t.
class Feature {
 public:
  virtual ~Feature() = default;
  virtual std::string name() const = 0;
  virtual int dimension() const = 0;
  virtual int order() const { return 0; }
  /// q[k] is q_{t-order+k}. `value` gets dimension() numbers. jacobian[k] (null, or null entries, when
  /// not wanted) gets d value / d q[k], dimension() x n, row-major.
  virtual void Evaluate(const double* const* q, double dt, double* value, double* const* jacobian) const = 0;
  /// A feature that is nothing but joint limits says so (a solver may then use variable bounds).
  virtual bool JointBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
    (void)lower;
    (void)upper;
    return false;
  }
  /// The value is affine in q (constant Jacobians), e.g. velocities and accelerations: a solver may
  /// then condense the costs on it into an equivalent, smaller least-squares term.
  virtual bool linear() const { return false; }
};

/// Features over the robot. Positions are in the world frame (the robot's base pose applied).
namespace features {
/// The world position of `point` (link coordinates) on `link`.
std::shared_ptr<Feature> Position(std::shared_ptr<const RobotModel> robot, Pose base, int link, Eigen::Vector3d point);
/// The same position expressed in the fixed world frame `reference`.
std::shared_ptr<Feature> RelativePosition(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                          Eigen::Vector3d point, Pose reference);
/// p_a - p_b of two robot points.
std::shared_ptr<Feature> PositionDifference(std::shared_ptr<const RobotModel> robot, Pose base, int link_a,
                                            Eigen::Vector3d point_a, int link_b, Eigen::Vector3d point_b);
/// The world direction of `axis` (link coordinates).
std::shared_ptr<Feature> Axis(std::shared_ptr<const RobotModel> robot, Pose base, int link, Eigen::Vector3d axis);
/// Scalar: the world direction of `axis` dotted with `direction` (1 when aligned).
std::shared_ptr<Feature> AxisAlignment(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                       Eigen::Vector3d axis, Eigen::Vector3d direction);
/// Scalar: signed distance of a robot point to the plane through `plane_point` with unit `normal`.
std::shared_ptr<Feature> PointPlaneDistance(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                            Eigen::Vector3d point, Eigen::Vector3d plane_point, Eigen::Vector3d normal);
/// Scalar: signed distance from robot collision shape `shape` of `link` (sphere or capsule) to a
/// scene body (positive apart).
std::shared_ptr<Feature> ShapeBodyDistance(std::shared_ptr<const RobotModel> robot, Pose base, int link, int shape,
                                           Body body);
/// Scalar: signed distance of a robot point to a scene body.
std::shared_ptr<Feature> PointBodyDistance(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                           Eigen::Vector3d point, Body body);
/// 2n: q - upper and lower - q (use as an inequality: <= 0 within the limits).
std::shared_ptr<Feature> JointLimits(Eigen::VectorXd lower, Eigen::VectorXd upper);
/// n: q itself (targets, homing).
std::shared_ptr<Feature> JointPosition(int n);
/// n: (q_t - q_{t-1}) / dt.
std::shared_ptr<Feature> Velocity(int n);
/// n: (q_t - 2 q_{t-1} + q_{t-2}) / dt^2 (the smoothness cost of the paper is its sum of squares).
std::shared_ptr<Feature> Acceleration(int n);
}  // namespace features

enum class ObjectiveType { kCost, kEq, kIneq };

/// One objective: scale * P * (feature - target) at every step in [first_step, last_step].
/// kCost adds its squared norm, kEq requires it to be 0, kIneq requires every entry <= 0.
struct Objective {
  std::string name;
  std::shared_ptr<const Feature> feature;
  ObjectiveType type = ObjectiveType::kCost;
  int first_step = 0;
  int last_step = 0;
  double scale = 1;
  Eigen::VectorXd target;      ///< empty: 0
  Eigen::MatrixXd projection;  ///< empty: identity; else rows x feature dimension
  int rows() const { return projection.size() ? static_cast<int>(projection.rows()) : feature->dimension(); }
};

/// Result of evaluating a problem at a trajectory (for checks, solvers and tests).
struct ProblemEvaluation {
  double cost = 0;  ///< sum of squared cost residuals
  double max_eq_violation = 0;
  double max_ineq_violation = 0;
  bool finite = true;
};

class TrajectoryProblem {
 public:
  /// `steps` >= 1 configurations after the prefix q_start, `dt` > 0 apart.
  TrajectoryProblem(std::shared_ptr<const RobotModel> robot, Pose base, Eigen::VectorXd q_start, int steps, double dt);

  const RobotModel& robot() const { return *robot_; }
  std::shared_ptr<const RobotModel> robot_ptr() const { return robot_; }
  const Pose& base() const { return base_; }
  const Eigen::VectorXd& q_start() const { return q_start_; }
  int steps() const { return steps_; }
  int dofs() const { return static_cast<int>(q_start_.size()); }
  double dt() const { return dt_; }
  const std::vector<Objective>& objectives() const { return objectives_; }

  /// Adds an objective; throws UsageError for a window outside [0, steps-1], a target or projection
  /// of the wrong size.
  TrajectoryProblem& Add(Objective objective);
  TrajectoryProblem& AddCost(std::string name, std::shared_ptr<const Feature> f, int first, int last, double scale = 1,
                             Eigen::VectorXd target = {});
  TrajectoryProblem& AddEq(std::string name, std::shared_ptr<const Feature> f, int first, int last, double scale = 1,
                           Eigen::VectorXd target = {});
  TrajectoryProblem& AddIneq(std::string name, std::shared_ptr<const Feature> f, int first, int last, double scale = 1,
                             Eigen::VectorXd target = {});

  /// An inverse-kinematics problem: one step, starting from (and pulled towards, with
  /// `homing_weight`) `seed`, within the joint limits. Add equalities for the pose wanted and solve it
  /// with any TrajectorySolver; the solution is row 0 of the trajectory.
  static TrajectoryProblem Ik(std::shared_ptr<const RobotModel> robot, Pose base, Eigen::VectorXd seed,
                              double homing_weight = 0.1);

  /// The step of phase time `phase` (KOMO's phases of steps_per_phase steps): round(phase * spp) - 1.
  static int StepOfPhase(double phase, int steps_per_phase);

  /// Poses the problem from another start configuration (the host does this when it chains
  /// segments). A default initial guess follows the new start; one set with set_initial_guess stays.
  /// Throws UsageError for a wrong size.
  void set_q_start(const Eigen::VectorXd& q_start);

  /// The initial guess solvers start from (default: q_start at every step).
  const Trajectory& initial_guess() const { return guess_; }
  void set_initial_guess(Trajectory guess);

  /// q_{t} for t in [-2, steps-1] (negative t: the prefix).
  const double* Configuration(const Trajectory& x, int t) const;

  ProblemEvaluation Evaluate(const Trajectory& x) const;

  /// What tells this problem apart from others of its shape, as numbers: q_start, then every
  /// objective's target times its scale (in the units of its rows). Two problems' signatures are
  /// comparable (the host picks warm starts by their distance) when their sizes match.
  std::vector<double> Signature() const;

 private:
  std::shared_ptr<const RobotModel> robot_;
  Pose base_;
  Eigen::VectorXd q_start_;
  int steps_;
  double dt_;
  void ResetGuess();

  std::vector<Objective> objectives_;
  Trajectory guess_;
  bool custom_guess_ = false;
};

/// One objective at one step, as solvers see it: the rows scale * P * (f - target) and their
/// Jacobians with respect to the variable configurations the rows depend on (the fixed prefix is
/// not a variable). Holds scratch space, so one evaluator serves one thread at a time.
class TermEvaluator {
 public:
  TermEvaluator(const TrajectoryProblem& problem, int objective, int step);

  const Objective& objective() const { return *objective_; }
  int step() const { return step_; }
  int rows() const { return objective_->rows(); }
  /// The variable steps the rows depend on, ascending (empty: only the prefix).
  const std::vector<int>& steps() const { return steps_; }

  /// q[i] is the configuration of steps()[i]. rows gets rows() values; jacobians[i] (null, or null
  /// entries, when not wanted) gets rows() x n, row-major. Returns false when anything is not finite.
  bool Evaluate(const double* const* q, double* rows, double* const* jacobians) const;

  /// Points the evaluator at the same objective and step of `problem`, which must have this one's
  /// shape (the same steps, joints and objectives' dimensions, orders and windows): for a solver
  /// that keeps its evaluators from one problem to the next of that shape. Throws UsageError when
  /// the objective does not match.
  void Rebind(const TrajectoryProblem& problem);

 private:
  const TrajectoryProblem* problem_;
  const Objective* objective_;
  int objective_index_;
  int order_ = 0, dofs_ = 0, rows_ = 0;  // of the objective it was built for
  int step_;
  std::vector<int> steps_;
  bool variable_[3] = {false, false, false};
  mutable std::vector<double> feature_jac_[3];
  mutable Eigen::VectorXd value_;
};

}  // namespace mops
