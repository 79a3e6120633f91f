#include "mops/trajectory_problem.hpp"

#include <cmath>

#include "mops/error.hpp"

namespace mops {
namespace {

using Jac = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// Writes a dimension x n block, row-major.
void Store(const Eigen::MatrixXd& m, double* out) {
  if (out == nullptr) return;
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out, m.rows(), m.cols()) = m;
}

class RobotFeature : public Feature {
 public:
  RobotFeature(std::shared_ptr<const RobotModel> robot, Pose base, int link)
      : robot_(std::move(robot)), base_(base), link_(link) {
    if (link_ < 0 || link_ >= static_cast<int>(robot_->links().size())) throw UsageError("feature: bad link index");
  }

 protected:
  // World position of a link point and its world Jacobian.
  Eigen::Vector3d WorldPoint(const double* q, const Eigen::Vector3d& point, Jac* J, Jac* Jw = nullptr) const {
    Eigen::Vector3d p;
    robot_->PointJacobian(q, link_, point, &p, J, Jw);
    if (J) *J = base_.R * *J;
    if (Jw) *Jw = base_.R * *Jw;
    return base_ * p;
  }
  std::string LinkName() const { return robot_->links()[link_].name; }

  std::shared_ptr<const RobotModel> robot_;
  Pose base_;
  int link_;
};

class PositionFeature final : public RobotFeature {
 public:
  PositionFeature(std::shared_ptr<const RobotModel> r, Pose base, int link, Eigen::Vector3d point, Pose reference,
                  bool relative)
      : RobotFeature(std::move(r), base, link), point_(point), reference_(reference), relative_(relative) {}
  std::string name() const override { return (relative_ ? "relative_position(" : "position(") + LinkName() + ")"; }
  int dimension() const override { return 3; }
  void Evaluate(const double* const* q, double, double* value, double* const* jacobian) const override {
    Jac J;
    const bool want = jacobian && jacobian[0];
    Eigen::Vector3d p = WorldPoint(q[0], point_, want ? &J : nullptr);
    if (relative_) {
      p = reference_.R.transpose() * (p - reference_.p);
      if (want) J = reference_.R.transpose() * J;
    }
    Eigen::Map<Eigen::Vector3d> out(value);
    out = p;
    if (want) Store(J, jacobian[0]);
  }

 private:
  Eigen::Vector3d point_;
  Pose reference_;
  bool relative_;
};

class DifferenceFeature final : public RobotFeature {
 public:
  DifferenceFeature(std::shared_ptr<const RobotModel> r, Pose base, int a, Eigen::Vector3d pa, int b, Eigen::Vector3d pb)
      : RobotFeature(std::move(r), base, a), point_a_(pa), link_b_(b), point_b_(pb) {}
  std::string name() const override { return "position_difference(" + LinkName() + ", " + robot_->links()[link_b_].name + ")"; }
  int dimension() const override { return 3; }
  void Evaluate(const double* const* q, double, double* value, double* const* jacobian) const override {
    const bool want = jacobian && jacobian[0];
    Jac Ja, Jb;
    Eigen::Vector3d pa, pb;
    robot_->PointJacobian(q[0], link_, point_a_, &pa, want ? &Ja : nullptr);
    robot_->PointJacobian(q[0], link_b_, point_b_, &pb, want ? &Jb : nullptr);
    Eigen::Map<Eigen::Vector3d> out(value);
    out = base_.R * (pa - pb);
    if (want) Store(base_.R * (Ja - Jb), jacobian[0]);
  }

 private:
  Eigen::Vector3d point_a_;
  int link_b_;
  Eigen::Vector3d point_b_;
};

class AxisFeature final : public RobotFeature {
 public:
  AxisFeature(std::shared_ptr<const RobotModel> r, Pose base, int link, Eigen::Vector3d axis,
              std::optional<Eigen::Vector3d> direction)
      : RobotFeature(std::move(r), base, link), axis_(axis.normalized()), direction_(direction) {}
  std::string name() const override { return (direction_ ? "axis_alignment(" : "axis(") + LinkName() + ")"; }
  int dimension() const override { return direction_ ? 1 : 3; }
  void Evaluate(const double* const* q, double, double* value, double* const* jacobian) const override {
    const bool want = jacobian && jacobian[0];
    LinkChain chain;
    robot_->Chain(q[0], link_, &chain);
    Jac Jw;
    if (want) {
      chain.AngularJacobian(&Jw);
      Jw = base_.R * Jw;
    }
    const Eigen::Vector3d a = base_.R * chain.pose.R * axis_;
    const int n = robot_->dofs();
    if (direction_) {
      value[0] = a.dot(*direction_);
      if (want) {
        const Eigen::Vector3d c = a.cross(*direction_);
        for (int i = 0; i < n; ++i) jacobian[0][i] = c.dot(Jw.col(i));
      }
      return;
    }
    Eigen::Map<Eigen::Vector3d> out(value);
    out = a;
    if (want) {
      Eigen::MatrixXd J(3, n);
      for (int i = 0; i < n; ++i) J.col(i) = Eigen::Vector3d(Jw.col(i)).cross(a);
      Store(J, jacobian[0]);
    }
  }

 private:
  Eigen::Vector3d axis_;
  std::optional<Eigen::Vector3d> direction_;
};

class PlaneFeature final : public RobotFeature {
 public:
  PlaneFeature(std::shared_ptr<const RobotModel> r, Pose base, int link, Eigen::Vector3d point, Eigen::Vector3d p0,
               Eigen::Vector3d n)
      : RobotFeature(std::move(r), base, link), point_(point), p0_(p0), normal_(n.normalized()) {}
  std::string name() const override { return "point_plane_distance(" + LinkName() + ")"; }
  int dimension() const override { return 1; }
  void Evaluate(const double* const* q, double, double* value, double* const* jacobian) const override {
    const bool want = jacobian && jacobian[0];
    Jac J;
    const Eigen::Vector3d p = WorldPoint(q[0], point_, want ? &J : nullptr);
    value[0] = normal_.dot(p - p0_);
    if (want) Store(normal_.transpose() * J, jacobian[0]);
  }

 private:
  Eigen::Vector3d point_, p0_, normal_;
};

class BodyDistanceFeature final : public RobotFeature {
 public:
  // A sphere (a == b) or capsule (segment a-b) of `radius` in link coordinates, against `body`.
  BodyDistanceFeature(std::shared_ptr<const RobotModel> r, Pose base, int link, Eigen::Vector3d a, Eigen::Vector3d b,
                      double radius, Body body)
      : RobotFeature(std::move(r), base, link), a_(a), b_(b), radius_(radius), body_(std::move(body)) {}
  std::string name() const override { return "distance(" + LinkName() + ", " + body_.name + ")"; }
  int dimension() const override { return 1; }
  void Evaluate(const double* const* q, double, double* value, double* const* jacobian) const override {
    LinkChain chain;
    robot_->Chain(q[0], link_, &chain);
    const Pose link = base_ * chain.pose;
    const Eigen::Vector3d wa = link * a_, wb = link * b_;
    auto dist = [&](double t) { return PointBodySignedDistance(body_, wa + t * (wb - wa), nullptr); };
    // The distance to a convex body is convex along the segment. When its slope at an end points
    // away from the segment, that end is the closest point (the common case: a palm above a table);
    // otherwise a golden-section search finds the interior minimum.
    double lo = 0, hi = 1;
    const Eigen::Vector3d along = wb - wa;
    Eigen::Vector3d g0, g1;
    PointBodySignedDistance(body_, wa, &g0);
    PointBodySignedDistance(body_, wb, &g1);
    if (g0.dot(along) >= 0) {
      hi = 0;
    } else if (g1.dot(along) <= 0) {
      lo = 1;
    } else if (along.squaredNorm() > 1e-16) {
      const double g = 0.5 * (std::sqrt(5.0) - 1);
      double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      double f1 = dist(x1), f2 = dist(x2);
      for (int i = 0; i < 40 && hi - lo > 1e-7; ++i) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - g * (hi - lo);
          f1 = dist(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + g * (hi - lo);
          f2 = dist(x2);
        }
      }
    }
    const double t = 0.5 * (lo + hi);
    const Eigen::Vector3d robot_point = chain.pose * (a_ + t * (b_ - a_));  // robot base frame
    Eigen::Vector3d gradient;
    const bool want = jacobian && jacobian[0];
    value[0] = PointBodySignedDistance(body_, base_ * robot_point, &gradient) - radius_;
    if (want) {
      Jac J;
      chain.PointJacobian(robot_point, &J);
      Store(gradient.transpose() * (base_.R * J), jacobian[0]);
    }
  }

 private:
  Eigen::Vector3d a_, b_;
  double radius_;
  Body body_;
};

class JointFeature final : public Feature {
 public:
  enum class Kind { kLimits, kPosition, kVelocity, kAcceleration };
  JointFeature(Kind kind, int n, Eigen::VectorXd lower = {}, Eigen::VectorXd upper = {})
      : kind_(kind), n_(n), lower_(std::move(lower)), upper_(std::move(upper)) {}
  std::string name() const override {
    switch (kind_) {
      case Kind::kLimits: return "joint_limits";
      case Kind::kPosition: return "joint_position";
      case Kind::kVelocity: return "velocity";
      case Kind::kAcceleration: return "acceleration";
    }
    return "joint";
  }
  int dimension() const override { return kind_ == Kind::kLimits ? 2 * n_ : n_; }
  int order() const override { return kind_ == Kind::kVelocity ? 1 : kind_ == Kind::kAcceleration ? 2 : 0; }
  bool linear() const override { return true; }
  bool JointBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override {
    if (kind_ != Kind::kLimits) return false;
    *lower = lower_;
    *upper = upper_;
    return true;
  }
  void Evaluate(const double* const* q, double dt, double* value, double* const* jacobian) const override {
    const int d = dimension();
    auto jac = [&](int k) -> double* { return jacobian && jacobian[k] ? jacobian[k] : nullptr; };
    for (int k = 0; k <= order(); ++k) {
      if (double* J = jac(k)) std::fill(J, J + d * n_, 0.0);
    }
    for (int i = 0; i < n_; ++i) {
      switch (kind_) {
        case Kind::kLimits:
          value[i] = q[0][i] - upper_[i];
          value[n_ + i] = lower_[i] - q[0][i];
          if (double* J = jac(0)) {
            J[i * n_ + i] = 1;
            J[(n_ + i) * n_ + i] = -1;
          }
          break;
        case Kind::kPosition:
          value[i] = q[0][i];
          if (double* J = jac(0)) J[i * n_ + i] = 1;
          break;
        case Kind::kVelocity:
          value[i] = (q[1][i] - q[0][i]) / dt;
          if (double* J = jac(0)) J[i * n_ + i] = -1 / dt;
          if (double* J = jac(1)) J[i * n_ + i] = 1 / dt;
          break;
        case Kind::kAcceleration: {
          const double h2 = dt * dt;
          value[i] = (q[2][i] - 2 * q[1][i] + q[0][i]) / h2;
          if (double* J = jac(0)) J[i * n_ + i] = 1 / h2;
          if (double* J = jac(1)) J[i * n_ + i] = -2 / h2;
          if (double* J = jac(2)) J[i * n_ + i] = 1 / h2;
          break;
        }
      }
    }
  }

 private:
  Kind kind_;
  int n_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace

namespace features {

std::shared_ptr<Feature> Position(std::shared_ptr<const RobotModel> robot, Pose base, int link, Eigen::Vector3d point) {
  return std::make_shared<PositionFeature>(std::move(robot), base, link, point, Pose(), false);
}
std::shared_ptr<Feature> RelativePosition(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                          Eigen::Vector3d point, Pose reference) {
  return std::make_shared<PositionFeature>(std::move(robot), base, link, point, reference, true);
}
std::shared_ptr<Feature> PositionDifference(std::shared_ptr<const RobotModel> robot, Pose base, int link_a,
                                            Eigen::Vector3d point_a, int link_b, Eigen::Vector3d point_b) {
  return std::make_shared<DifferenceFeature>(std::move(robot), base, link_a, point_a, link_b, point_b);
}
std::shared_ptr<Feature> Axis(std::shared_ptr<const RobotModel> robot, Pose base, int link, Eigen::Vector3d axis) {
  return std::make_shared<AxisFeature>(std::move(robot), base, link, axis, std::nullopt);
}
std::shared_ptr<Feature> AxisAlignment(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                       Eigen::Vector3d axis, Eigen::Vector3d direction) {
  return std::make_shared<AxisFeature>(std::move(robot), base, link, axis, direction.normalized());
}
std::shared_ptr<Feature> PointPlaneDistance(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                            Eigen::Vector3d point, Eigen::Vector3d plane_point, Eigen::Vector3d normal) {
  return std::make_shared<PlaneFeature>(std::move(robot), base, link, point, plane_point, normal);
}
std::shared_ptr<Feature> ShapeBodyDistance(std::shared_ptr<const RobotModel> robot, Pose base, int link, int shape,
                                           Body body) {
  const auto& shapes = robot->links().at(link).collisions;
  if (shape < 0 || shape >= static_cast<int>(shapes.size())) {
    throw UsageError("ShapeBodyDistance: link '" + robot->links()[link].name + "' has " + std::to_string(shapes.size()) +
                     " collision shapes");
  }
  const CollisionShape& s = shapes[shape];
  if (s.type == CollisionShape::Type::kBox) throw UsageError("ShapeBodyDistance: robot boxes are not supported; use spheres or capsules");
  const Eigen::Vector3d half = s.origin.R.col(2) * (s.type == CollisionShape::Type::kCapsule ? s.length / 2 : 0.0);
  return std::make_shared<BodyDistanceFeature>(std::move(robot), base, link, s.origin.p - half, s.origin.p + half,
                                               s.radius, std::move(body));
}
std::shared_ptr<Feature> PointBodyDistance(std::shared_ptr<const RobotModel> robot, Pose base, int link,
                                           Eigen::Vector3d point, Body body) {
  return std::make_shared<BodyDistanceFeature>(std::move(robot), base, link, point, point, 0.0, std::move(body));
}
std::shared_ptr<Feature> JointLimits(Eigen::VectorXd lower, Eigen::VectorXd upper) {
  const int n = static_cast<int>(lower.size());
  return std::make_shared<JointFeature>(JointFeature::Kind::kLimits, n, std::move(lower), std::move(upper));
}
std::shared_ptr<Feature> JointPosition(int n) { return std::make_shared<JointFeature>(JointFeature::Kind::kPosition, n); }
std::shared_ptr<Feature> Velocity(int n) { return std::make_shared<JointFeature>(JointFeature::Kind::kVelocity, n); }
std::shared_ptr<Feature> Acceleration(int n) {
  return std::make_shared<JointFeature>(JointFeature::Kind::kAcceleration, n);
}

}  // namespace features

TrajectoryProblem::TrajectoryProblem(std::shared_ptr<const RobotModel> robot, Pose base, Eigen::VectorXd q_start,
                                     int steps, double dt)
    : robot_(std::move(robot)), base_(base), q_start_(std::move(q_start)), steps_(steps), dt_(dt) {
  if (!robot_) throw UsageError("TrajectoryProblem: no robot");
  if (q_start_.size() != robot_->dofs()) {
    throw UsageError("TrajectoryProblem: q_start has " + std::to_string(q_start_.size()) + " values, the robot " +
                     std::to_string(robot_->dofs()) + " joints");
  }
  if (steps_ < 1 || !(dt_ > 0)) throw UsageError("TrajectoryProblem: needs steps >= 1 and dt > 0");
  ResetGuess();
}

void TrajectoryProblem::ResetGuess() {
  guess_.steps = steps_;
  guess_.dofs = dofs();
  guess_.dt = dt_;
  guess_.q.resize(static_cast<std::size_t>(steps_ * dofs()));
  for (int t = 0; t < steps_; ++t) Eigen::Map<Eigen::VectorXd>(guess_.row(t), dofs()) = q_start_;
  custom_guess_ = false;
}

std::vector<double> TrajectoryProblem::Signature() const {
  std::vector<double> s(q_start_.data(), q_start_.data() + q_start_.size());
  for (const Objective& o : objectives_) {
    for (Eigen::Index i = 0; i < o.target.size(); ++i) s.push_back(o.scale * o.target[i]);
  }
  return s;
}

void TrajectoryProblem::set_q_start(const Eigen::VectorXd& q_start) {
  if (q_start.size() != robot_->dofs()) {
    throw UsageError("TrajectoryProblem::set_q_start: " + std::to_string(q_start.size()) + " values, the robot has " +
                     std::to_string(robot_->dofs()) + " joints");
  }
  q_start_ = q_start;
  if (!custom_guess_) ResetGuess();
}

TrajectoryProblem& TrajectoryProblem::Add(Objective o) {
  if (!o.feature) throw UsageError("objective '" + o.name + "' has no feature");
  if (o.first_step < 0 || o.last_step >= steps_ || o.first_step > o.last_step) {
    throw UsageError("objective '" + o.name + "': steps [" + std::to_string(o.first_step) + ", " +
                     std::to_string(o.last_step) + "] are not within [0, " + std::to_string(steps_ - 1) + "]");
  }
  if (o.feature->order() < 0 || o.feature->order() > 2) {
    throw UsageError("objective '" + o.name + "': feature '" + o.feature->name() + "' has order " +
                     std::to_string(o.feature->order()) + "; features depend on 1 to 3 consecutive steps (order 0, 1 or 2)");
  }
  const int d = o.feature->dimension();
  if (o.target.size() != 0 && o.target.size() != d) {
    throw UsageError("objective '" + o.name + "': target has " + std::to_string(o.target.size()) + " values, the feature " +
                     std::to_string(d));
  }
  if (o.projection.size() != 0 && o.projection.cols() != d) {
    throw UsageError("objective '" + o.name + "': projection has " + std::to_string(o.projection.cols()) +
                     " columns, the feature " + std::to_string(d) + " values");
  }
  if (o.name.empty()) o.name = o.feature->name();
  objectives_.push_back(std::move(o));
  return *this;
}

TrajectoryProblem& TrajectoryProblem::AddCost(std::string name, std::shared_ptr<const Feature> f, int first, int last,
                                              double scale, Eigen::VectorXd target) {
  return Add(Objective{std::move(name), std::move(f), ObjectiveType::kCost, first, last, scale, std::move(target), {}});
}
TrajectoryProblem& TrajectoryProblem::AddEq(std::string name, std::shared_ptr<const Feature> f, int first, int last,
                                            double scale, Eigen::VectorXd target) {
  return Add(Objective{std::move(name), std::move(f), ObjectiveType::kEq, first, last, scale, std::move(target), {}});
}
TrajectoryProblem& TrajectoryProblem::AddIneq(std::string name, std::shared_ptr<const Feature> f, int first, int last,
                                              double scale, Eigen::VectorXd target) {
  return Add(Objective{std::move(name), std::move(f), ObjectiveType::kIneq, first, last, scale, std::move(target), {}});
}

TrajectoryProblem TrajectoryProblem::Ik(std::shared_ptr<const RobotModel> robot, Pose base, Eigen::VectorXd seed,
                                         double homing_weight) {
  const Eigen::VectorXd lower = robot->LowerLimits(), upper = robot->UpperLimits();
  TrajectoryProblem p(robot, base, seed, 1, 1.0);
  p.AddCost("homing", features::JointPosition(p.dofs()), 0, 0, homing_weight, seed);
  p.AddIneq("limits", features::JointLimits(lower, upper), 0, 0);
  return p;
}

int TrajectoryProblem::StepOfPhase(double phase, int steps_per_phase) {
  return static_cast<int>(std::lround(phase * steps_per_phase)) - 1;
}

void TrajectoryProblem::set_initial_guess(Trajectory guess) {
  if (guess.steps != steps_ || guess.dofs != dofs() || guess.q.size() != static_cast<std::size_t>(steps_ * dofs())) {
    throw UsageError("TrajectoryProblem::set_initial_guess: expected " + std::to_string(steps_) + " x " +
                     std::to_string(dofs()) + " values");
  }
  guess.dt = dt_;
  guess_ = std::move(guess);
  custom_guess_ = true;
}

const double* TrajectoryProblem::Configuration(const Trajectory& x, int t) const {
  return t < 0 ? q_start_.data() : x.row(t);
}

ProblemEvaluation TrajectoryProblem::Evaluate(const Trajectory& x) const {
  // Step-major, so the features of one step reuse its forward kinematics (RobotModel::Chain's
  // cache); each objective's cost is summed over its steps in order, then the objectives in order.
  ProblemEvaluation e;
  std::vector<double> costs(objectives_.size(), 0.0);
  int max_dimension = 0;
  for (const Objective& o : objectives_) max_dimension = std::max({max_dimension, o.feature->dimension(), o.rows()});
  Eigen::VectorXd value(max_dimension), r(max_dimension);
  for (int t = 0; t < steps_; ++t) {
    for (std::size_t oi = 0; oi < objectives_.size(); ++oi) {
      const Objective& o = objectives_[oi];
      if (t < o.first_step || t > o.last_step) continue;
      const int d = o.feature->dimension();
      const double* q[3];
      for (int k = 0; k <= o.feature->order(); ++k) q[k] = Configuration(x, t - o.feature->order() + k);
      o.feature->Evaluate(q, dt_, value.data(), nullptr);
      auto v = value.head(d);
      if (o.target.size()) v -= o.target;
      const int m = o.rows();
      auto rows = r.head(m);
      if (o.projection.size()) {
        rows.noalias() = o.projection * v;
      } else {
        rows = v;
      }
      rows *= o.scale;
      if (!rows.allFinite()) e.finite = false;
      switch (o.type) {
        case ObjectiveType::kCost: costs[oi] += rows.squaredNorm(); break;
        case ObjectiveType::kEq: e.max_eq_violation = std::max(e.max_eq_violation, rows.cwiseAbs().maxCoeff()); break;
        case ObjectiveType::kIneq: e.max_ineq_violation = std::max(e.max_ineq_violation, rows.maxCoeff()); break;
      }
    }
  }
  for (double c : costs) e.cost += c;
  return e;
}

TermEvaluator::TermEvaluator(const TrajectoryProblem& problem, int objective, int step)
    : problem_(&problem),
      objective_(&problem.objectives().at(static_cast<std::size_t>(objective))),
      objective_index_(objective),
      step_(step) {
  order_ = objective_->feature->order();
  dofs_ = problem.dofs();
  rows_ = objective_->rows();
  const int order = objective_->feature->order();
  const int d = objective_->feature->dimension(), n = problem.dofs();
  for (int k = 0; k <= order; ++k) {
    const int t = step - order + k;
    variable_[k] = t >= 0;
    if (variable_[k]) steps_.push_back(t);
    feature_jac_[k].resize(static_cast<std::size_t>(d * n));
  }
  value_.resize(d);
}

void TermEvaluator::Rebind(const TrajectoryProblem& problem) {
  // The old problem may be gone: compare with what the evaluator was built for.
  const Objective* o = objective_index_ < static_cast<int>(problem.objectives().size())
                           ? &problem.objectives()[static_cast<std::size_t>(objective_index_)]
                           : nullptr;
  if (o == nullptr || problem.dofs() != dofs_ || o->feature->order() != order_ ||
      o->feature->dimension() != static_cast<int>(value_.size()) || o->rows() != rows_ || step_ < o->first_step ||
      step_ > o->last_step) {
    throw UsageError("TermEvaluator::Rebind: objective " + std::to_string(objective_index_) +
                     " of the new problem does not have the shape of the old one");
  }
  problem_ = &problem;
  objective_ = o;
}

bool TermEvaluator::Evaluate(const double* const* q, double* rows, double* const* jacobians) const {
  const Objective& o = *objective_;
  const int order = o.feature->order();
  const int n = problem_->dofs(), d = o.feature->dimension(), m = o.rows();
  const double* configurations[3];
  double* jp[3] = {nullptr, nullptr, nullptr};
  int block = 0;
  for (int k = 0; k <= order; ++k) {
    configurations[k] = variable_[k] ? q[block] : problem_->q_start().data();
    if (variable_[k] && jacobians && jacobians[block]) jp[k] = feature_jac_[k].data();
    if (variable_[k]) ++block;
  }
  o.feature->Evaluate(configurations, problem_->dt(), value_.data(), jp);
  if (o.target.size()) value_ -= o.target;
  Eigen::Map<Eigen::VectorXd> r(rows, m);
  if (o.projection.size()) {
    r.noalias() = o.scale * (o.projection * value_);
  } else {
    r = o.scale * value_;
  }
  if (!r.allFinite()) return false;
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  block = 0;
  for (int k = 0; k <= order; ++k) {
    if (!variable_[k]) continue;
    if (jacobians && jacobians[block]) {
      Eigen::Map<const RowMatrix> J(feature_jac_[k].data(), d, n);
      Eigen::Map<RowMatrix> out(jacobians[block], m, n);
      if (o.projection.size()) {
        out.noalias() = o.scale * (o.projection * J);
      } else {
        out = o.scale * J;
      }
      if (!out.allFinite()) return false;
    }
    ++block;
  }
  return true;
}

}  // namespace mops
