// simbody: the arm as a torque-limited multibody (Simbody 3.7, Debian's libsimbody-dev) tracking the
// planned trajectory with a joint-space impedance servo and gravity compensation, in compliant
// contact with the scene's static surfaces. Built from the scene's RobotModel: one Pin per revolute
// joint (about the URDF axis), welds for fixed, frozen and mimic joints, the URDF's <inertial>s
// shifted to Simbody's body-origin convention (links without one get a negligible mass). A robot
// frame observed against a static body (the draw environment's pen tip on its board) becomes a
// sphere of `tip_radius` centred on the frame, in Hunt-Crossley/Hertz contact with a half-space (a
// plane body, or the box face that faces the frame at the start). Movable bodies are not simulated:
// pushing is mujoco's. Integration: Runge-Kutta-Merson, error-controlled.
//
// The servo, on a cubic Hermite reference through the waypoints, the whole torque clamped at the
// URDF's effort (the status message says how often a limit was hit): computed torque (default),
// tau = M(q) (a_ref + w^2 e + 2 zeta w e') + c(q, v) - g(q), or a per-joint impedance, tau = kp e +
// kd e' - g(q) with kp = I w^2 and kd = 2 zeta I w from the mass matrix's diagonal at the start
// (e = q_ref - q, g gravity's generalised force).
//
// The Simbody side is arm.cpp (C++17, no NDEBUG; arm.hpp says why); this file turns the scene into
// its links, spheres and half-spaces and the samples into the domain-free rollout.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "arm.hpp"
#include "mops/error.hpp"
#include "mops/simulator.hpp"

namespace mops::simulators {
namespace {

struct SimbodyOptions {
  double accuracy = 1e-4;
  double max_step = 0.02;
  double servo_frequency = 10;  // Hz
  double servo_damping_ratio = 1;
  std::string servo = "computed_torque";
  double tip_radius = 0.001;
  double stiffness = 1e8;     // Pa
  double dissipation = 10;    // s/m
  double static_friction = 0.3;
  double dynamic_friction = 0.2;
  double viscous_friction = 0;
  double transition_velocity = 1e-3;
  double min_contact_force = 0;

  static void Declare(OptionsDeclaration<SimbodyOptions>& d) {
    d.Add("accuracy", &SimbodyOptions::accuracy, "Runge-Kutta-Merson's relative accuracy.").InRange(1e-10, 1);
    d.Add("max_step", &SimbodyOptions::max_step,
          "Largest integration step (s). The contacts are spheres on half-spaces, which no step can pass "
          "over; the error control resolves their onset (0.02 against 5 ms: costs within 0.03 %, a third less CPU; "
          "simulators/simbody/README.md).")
        .Above(0);
    d.Add("servo", &SimbodyOptions::servo,
          "computed_torque: tau = M(q) (a_ref + w^2 e + 2 zeta w e') + c(q, v) - g(q), the reference's "
          "acceleration fed forward and every mode of the error at w; impedance: tau = kp e + kd e' - g(q) per "
          "joint (kp = I w^2, kd = 2 zeta I w, I the mass matrix's diagonal at the start).")
        .OneOf({"computed_torque", "impedance"});
    d.Add("servo_frequency", &SimbodyOptions::servo_frequency,
          "Natural frequency of the servo's tracking error (Hz).")
        .Above(0);
    d.Add("servo_damping_ratio", &SimbodyOptions::servo_damping_ratio, "Damping ratio of the servo's tracking error.")
        .AtLeast(0);
    d.Add("tip_radius", &SimbodyOptions::tip_radius,
          "Radius of the sphere centred on a robot frame observed in contact (m): a plan that puts the frame on "
          "a surface presses the sphere into it by this much.")
        .Above(0);
    d.Add("stiffness", &SimbodyOptions::stiffness, "Contact stiffness of both surfaces (Pa, Hertz law).").Above(0);
    d.Add("dissipation", &SimbodyOptions::dissipation, "Hunt-Crossley dissipation of both surfaces (s/m).").AtLeast(0);
    d.Add("static_friction", &SimbodyOptions::static_friction, "Static friction coefficient.").AtLeast(0);
    d.Add("dynamic_friction", &SimbodyOptions::dynamic_friction,
          "Dynamic friction coefficient (at most static_friction).")
        .AtLeast(0);
    d.Add("viscous_friction", &SimbodyOptions::viscous_friction, "Viscous friction coefficient (s/m).").AtLeast(0);
    d.Add("transition_velocity", &SimbodyOptions::transition_velocity,
          "Slip speed below which friction is treated as sticking (m/s; Simbody has no true stiction).")
        .Above(0);
    d.Add("min_contact_force", &SimbodyOptions::min_contact_force,
          "A step counts as contact while the normal force exceeds this (N).")
        .AtLeast(0);
  }
};

// Rotation taking z to the unit vector `axis`.
Eigen::Matrix3d ZTo(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
}

// A link's URDF <inertial> in Simbody's convention: mass, centre of mass and inertia about the
// link origin, in link axes (links without one get a negligible mass).
void SetMass(const LinkInertial& in, simbody_arm::Link* l) {
  if (in.mass <= 0) return;
  const Eigen::Vector3d c = in.origin.p;
  const Eigen::Matrix3d I_com = in.origin.R * in.inertia * in.origin.R.transpose();
  l->mass = in.mass;
  l->com = c;
  l->inertia = I_com + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

// A robot frame observed in contact with a static surface: its sphere and the half-space.
struct Touch {
  std::size_t pair = 0;
  int link = -1;
  Pose offset;               // the frame in link coordinates
  Eigen::Vector3d point;     // a point of the surface (world)
  Eigen::Vector3d normal;    // its outward unit normal (world)
};

class Simbody final : public Simulator {
 public:
  explicit Simbody(const SimbodyOptions& o) : o_(o) {}

 protected:
  void DoSimulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                  const StopCondition& stop, Rollout* rollout) const override {
    try {
      Run(scene, trajectory, observe, stop, rollout);
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {  // what Simbody refuses: one failed simulation
      rollout->status = SimulationStatus::kFailed;
      rollout->message = std::string("simbody: ") + e.what();
    }
  }

 private:
  void Run(const Scene& scene, const Trajectory& trajectory, const Observation& observe, const StopCondition& stop,
           Rollout* rollout) const {
    const RobotModel& robot = scene.robot();
    const int n = robot.dofs();
    if (o_.dynamic_friction > o_.static_friction) {
      throw ConfigError(SourceLocation{}, "simulator/simbody: dynamic_friction must not exceed static_friction");
    }
    std::vector<Touch> touches;
    if (!Touches(scene, observe, &touches, rollout)) return;

    // The tree: the base welded to ground, then every joint once its parent link exists.
    std::vector<simbody_arm::Link> links;
    std::vector<int> index(robot.links().size(), -1);  // robot link -> arm link
    const int root = robot.joints().empty() ? 0 : robot.joints().front().parent;
    simbody_arm::Link base;
    base.R_PF = scene.base().R;
    base.p_PF = scene.base().p;
    SetMass(robot.links()[static_cast<std::size_t>(root)].inertial, &base);
    links.push_back(base);
    index[static_cast<std::size_t>(root)] = 0;
    const std::vector<double> zero_q(static_cast<std::size_t>(n), 0.0);
    for (std::size_t pass = 0; pass <= robot.joints().size(); ++pass) {
      for (const RobotJoint& j : robot.joints()) {
        const auto parent = static_cast<std::size_t>(j.parent), child = static_cast<std::size_t>(j.child);
        if (index[parent] < 0 || index[child] >= 0) continue;
        simbody_arm::Link l;
        l.parent = index[parent];
        SetMass(robot.links()[child].inertial, &l);
        if (j.dof >= 0 && j.type == RobotJoint::Type::kRevolute) {
          // A pin turns about the common z of F (on the parent) and M (on the child).
          const Eigen::Matrix3d A = ZTo(j.axis);
          l.pin = true;
          l.dof = j.dof;
          l.R_PF = j.origin.R * A;
          l.p_PF = j.origin.p;
          l.R_BM = A;
        } else if (j.dof >= 0) {
          throw ConfigError(SourceLocation{}, "simulator/simbody: joint '" + j.name +
                                                  "' is prismatic; only revolute joints are simulated (freeze it)");
        } else {
          // Fixed, frozen or mimic: welded where the model puts it.
          const Pose at = robot.LinkPose(zero_q.data(), j.parent).Inverse() * robot.LinkPose(zero_q.data(), j.child);
          l.R_PF = at.R;
          l.p_PF = at.p;
        }
        index[child] = static_cast<int>(links.size());
        links.push_back(l);
      }
    }
    for (std::size_t l = 0; l < index.size(); ++l) {
      if (index[l] < 0) {
        throw ConfigError(SourceLocation{}, "simulator/simbody: link '" + robot.links()[l].name +
                                                "' is not connected to the base");
      }
    }
    std::vector<simbody_arm::Sphere> spheres;
    std::vector<simbody_arm::HalfSpace> half_spaces;
    for (const Touch& t : touches) {
      spheres.push_back({index[static_cast<std::size_t>(t.link)], t.offset.p});
      half_spaces.push_back({t.point, t.normal});
    }
    simbody_arm::Settings settings;
    settings.accuracy = o_.accuracy;
    settings.max_step = o_.max_step;
    settings.servo_frequency = o_.servo_frequency;
    settings.servo_damping_ratio = o_.servo_damping_ratio;
    settings.computed_torque = o_.servo == "computed_torque";
    settings.radius = o_.tip_radius;
    settings.stiffness = o_.stiffness;
    settings.dissipation = o_.dissipation;
    settings.static_friction = o_.static_friction;
    settings.dynamic_friction = o_.dynamic_friction;
    settings.viscous_friction = o_.viscous_friction;
    settings.transition_velocity = o_.transition_velocity;
    Eigen::VectorXd effort(n);
    for (int k = 0; k < n; ++k) effort[k] = std::isfinite(robot.DofJoint(k).effort) ? robot.DofJoint(k).effort : INFINITY;
    const ServoReference reference(scene.q(), trajectory);
    simbody_arm::Arm arm(links, spheres, half_spaces, settings, effort, scene.q(),
                         [&reference](double t, Eigen::VectorXd* q, Eigen::VectorXd* v) { reference.At(t, q, v); });

    const int T = trajectory.steps;
    rollout->executed.dofs = n;
    rollout->executed.dt = trajectory.dt;
    rollout->traces.resize(observe.frames.size());
    for (std::size_t i = 0; i < observe.frames.size(); ++i) rollout->traces[i].frame = observe.frames[i];
    std::vector<int> open(observe.contact_pairs.size(), -1);
    std::vector<std::vector<double>> force(observe.contact_pairs.size());
    std::vector<int> limit_steps(static_cast<std::size_t>(n), 0);
    double max_error = 0;
    simbody_arm::Sample sample;
    Eigen::VectorXd q = scene.q();
    for (int t = 0; t < T; ++t) {
      if (stop.StopRequested()) {
        rollout->status = SimulationStatus::kStopped;
        rollout->message = "stopped at step " + std::to_string(t);
        return;
      }
      if (!arm.StepTo((t + 1) * trajectory.dt, &sample, [&stop] { return stop.StopRequested(); })) {
        rollout->status = SimulationStatus::kStopped;
        rollout->message = "stopped at step " + std::to_string(t);
        return;
      }
      q = sample.q;
      if (!q.allFinite()) {
        rollout->status = SimulationStatus::kDiverged;
        rollout->message = "the joint state became non-finite at step " + std::to_string(t);
        return;
      }
      rollout->executed.q.insert(rollout->executed.q.end(), q.data(), q.data() + n);
      ++rollout->executed.steps;
      rollout->joint_torques.insert(rollout->joint_torques.end(), sample.tau.data(), sample.tau.data() + n);
      for (int k = 0; k < n; ++k) {
        limit_steps[static_cast<std::size_t>(k)] += sample.saturated[static_cast<std::size_t>(k)];
        max_error = std::max(max_error, std::abs(q[k] - trajectory.row(t)[k]));
      }
      for (std::size_t i = 0; i < observe.frames.size(); ++i)
        rollout->traces[i].poses.push_back(scene.WorldPoseAt(observe.frames[i], q.data()));
      // Normal forces: each contact force goes to the touch whose frame is nearest to its point.
      std::vector<double> normal(observe.contact_pairs.size(), 0.0);
      for (std::size_t c = 0; c < sample.contact_points.size(); ++c) {
        const Touch* nearest = nullptr;
        double best = INFINITY;
        for (const Touch& touch : touches) {
          const Eigen::Vector3d at = scene.WorldPoseAt(observe.contact_pairs[touch.pair].first, q.data()).p;
          const double d = (at - sample.contact_points[c]).norm();
          if (d < best) best = d, nearest = &touch;
        }
        if (nearest != nullptr) normal[nearest->pair] += std::abs(sample.forces_on_spheres[c].dot(nearest->normal));
      }
      for (const Touch& touch : touches) {
        const std::size_t p = touch.pair;
        const bool touching = normal[p] > o_.min_contact_force;
        if (touching && open[p] < 0) open[p] = t;
        if (touching) force[p].push_back(normal[p]);
        if (!touching && open[p] >= 0) {
          rollout->contacts.push_back(ContactInterval{observe.contact_pairs[p].first, observe.contact_pairs[p].second,
                                                      open[p], t - 1, std::move(force[p])});
          force[p].clear();
          open[p] = -1;
        }
      }
    }
    for (const Touch& touch : touches) {
      const std::size_t p = touch.pair;
      if (open[p] >= 0) {
        rollout->contacts.push_back(ContactInterval{observe.contact_pairs[p].first, observe.contact_pairs[p].second,
                                                    open[p], T - 1, std::move(force[p])});
      }
    }
    std::sort(rollout->contacts.begin(), rollout->contacts.end(),
              [](const ContactInterval& a, const ContactInterval& b) { return a.first_step < b.first_step; });
    rollout->final_q = q;
    rollout->bodies = scene.bodies();
    rollout->max_tracking_error = max_error;
    std::string limits;
    for (int k = 0; k < n; ++k) {
      if (limit_steps[static_cast<std::size_t>(k)] > 0) {
        limits += (limits.empty() ? "" : ", ") + robot.DofJoint(k).name + " (" +
                  std::to_string(limit_steps[static_cast<std::size_t>(k)]) + " steps)";
      }
    }
    if (!limits.empty()) rollout->message = "torque limit hit: " + limits;
    rollout->status = SimulationStatus::kOk;
  }

  // The observed (robot frame, static surface) pairs; false (with the rollout failed) for a pair
  // this simulator cannot model.
  bool Touches(const Scene& scene, const Observation& observe, std::vector<Touch>* touches, Rollout* rollout) const {
    const RobotModel& robot = scene.robot();
    for (std::size_t p = 0; p < observe.contact_pairs.size(); ++p) {
      const auto& [a, b] = observe.contact_pairs[p];
      const Body& surface = scene.body(b);
      Touch t;
      t.pair = p;
      if (robot.HasLink(a)) {
        t.link = robot.LinkIndex(a);
      } else {
        for (const SceneFrame& f : scene.frames()) {
          if (f.name == a && robot.HasLink(f.parent)) {
            t.link = robot.LinkIndex(f.parent);
            t.offset = f.offset;
          }
        }
      }
      if (t.link < 0 || surface.mass > 0 ||
          (surface.shape != Body::Shape::kPlane && surface.shape != Body::Shape::kBox)) {
        rollout->status = SimulationStatus::kFailed;
        rollout->message = "simbody simulates a robot frame against a static plane or box only, not ('" + a + "', '" +
                           b + "'): movable bodies are mujoco's";
        return false;
      }
      if (surface.shape == Body::Shape::kPlane) {
        t.normal = surface.pose.R.col(2);
        t.point = surface.pose.p;
      } else {  // the box face that faces the frame at the start
        const Eigen::Vector3d local = surface.pose.Inverse() * scene.WorldPose(a).p;
        int axis = 0;
        double best = -INFINITY;
        for (int i = 0; i < 3; ++i) {
          const double out = std::abs(local[i]) - surface.size[i] / 2;
          if (out > best) best = out, axis = i;
        }
        const double sign = local[axis] >= 0 ? 1.0 : -1.0;
        t.normal = sign * surface.pose.R.col(axis);
        t.point = surface.pose.p + t.normal * (surface.size[axis] / 2);
      }
      touches->push_back(t);
    }
    return true;
  }

  SimbodyOptions o_;
};

}  // namespace
}  // namespace mops::simulators

MOPS_PLUGIN(mops::Simulator, "simbody",
            "Torque-limited multibody arm (Simbody) tracking the plan, in compliant contact with static surfaces",
            mops::simulators::Simbody, mops::simulators::SimbodyOptions)
