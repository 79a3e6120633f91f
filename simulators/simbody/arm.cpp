// The arm in Simbody: bodies, mobilizers, gravity, the servo as a custom force, compliant contact
// (sphere on half-space, Hertz with Hunt-Crossley dissipation) and the integrator. See arm.hpp for
// why this file is C++17 and sees no mops header.
#include "arm.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cmath>

namespace mops::simbody_arm {
namespace {

SimTK::Vec3 ToVec(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d FromVec(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

SimTK::Rotation ToRotation(const Eigen::Matrix3d& R) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return SimTK::Rotation(m, true);
}

// The servo, clamped at the effort. Impedance: tau = kp (q_ref - q) + kd (v_ref - v) - (gravity's
// generalised force). Computed torque: the inverse dynamics of the desired acceleration a_ref +
// w^2 (q_ref - q) + 2 zeta w (v_ref - v) with gravity as the applied force, i.e. M a + c - g.
struct Servo {
  std::vector<SimTK::MobilizedBody> joints;  // one Pin per dof
  std::vector<double> kp, kd, effort;
  bool computed_torque = false;
  double w2 = 0, two_zeta_w = 0;  // computed torque's gains (1/s^2, 1/s)
  ReferenceFunction reference;
  const SimTK::Force::Gravity* gravity = nullptr;
  const SimTK::SimbodyMatterSubsystem* matter = nullptr;

  // The reference's acceleration by central differences of its velocity (exact inside a cubic
  // Hermite piece, whose velocity is quadratic; the mean of both sides at a knot).
  Eigen::VectorXd Acceleration(double t, int n) const {
    constexpr double h = 1e-5;
    Eigen::VectorXd q(n), v_before(n), v_after(n);
    const double t0 = std::max(0.0, t - h);
    reference(t0, &q, &v_before);
    reference(t + h, &q, &v_after);
    return (v_after - v_before) / (t + h - t0);
  }

  Eigen::VectorXd Torques(const SimTK::State& state, std::vector<char>* saturated) const {
    const int n = static_cast<int>(joints.size());
    Eigen::VectorXd q_ref(n), v_ref(n), tau(n);
    reference(state.getTime(), &q_ref, &v_ref);
    // Per mobility: computed torque's full torque (M a + c - g), or the impedance servo's gravity
    // term g alone.
    SimTK::Vector f;
    if (computed_torque) {
      const Eigen::VectorXd a_ref = Acceleration(state.getTime(), n);
      SimTK::Vector a(state.getNU(), 0.0);
      for (int k = 0; k < n; ++k) {
        const SimTK::MobilizedBody& j = joints[static_cast<std::size_t>(k)];
        const double q = j.getOneQ(state, SimTK::MobilizerQIndex(0)), v = j.getOneU(state, SimTK::MobilizerUIndex(0));
        a[j.getFirstUIndex(state)] = a_ref[k] + w2 * (q_ref[k] - q) + two_zeta_w * (v_ref[k] - v);
      }
      // Residual = M a + c - (the applied forces' generalised force): here gravity's.
      matter->calcResidualForceIgnoringConstraints(state, SimTK::Vector(state.getNU(), 0.0),
                                                   gravity->getBodyForces(state), a, f);
    } else {
      matter->multiplyBySystemJacobianTranspose(state, gravity->getBodyForces(state), f);
    }
    for (int k = 0; k < n; ++k) {
      const SimTK::MobilizedBody& j = joints[static_cast<std::size_t>(k)];
      const double q = j.getOneQ(state, SimTK::MobilizerQIndex(0)), v = j.getOneU(state, SimTK::MobilizerUIndex(0));
      const double raw = computed_torque ? f[j.getFirstUIndex(state)]
                                         : kp[static_cast<std::size_t>(k)] * (q_ref[k] - q) +
                                               kd[static_cast<std::size_t>(k)] * (v_ref[k] - v) - f[j.getFirstUIndex(state)];
      const double e = effort[static_cast<std::size_t>(k)];
      const double limited = std::clamp(raw, -e, e);
      if (saturated) (*saturated)[static_cast<std::size_t>(k)] = limited != raw;
      tau[k] = limited;
    }
    return tau;
  }
};

class ServoForce final : public SimTK::Force::Custom::Implementation {
 public:
  explicit ServoForce(const Servo* servo) : servo_(servo) {}
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const Eigen::VectorXd tau = servo_->Torques(state, nullptr);
    for (std::size_t k = 0; k < servo_->joints.size(); ++k) {
      servo_->joints[k].applyOneMobilityForce(state, SimTK::MobilizerUIndex(0), tau[static_cast<Eigen::Index>(k)],
                                               mobility_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const Servo* servo_;
};

}  // namespace

struct Arm::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  SimTK::Force::Gravity gravity{forces, matter, -SimTK::ZAxis, 9.81};
  Servo servo;
  std::unique_ptr<SimTK::RungeKuttaMersonIntegrator> integrator;
  std::unique_ptr<SimTK::TimeStepper> stepper;
};

Arm::Arm(const std::vector<Link>& links, const std::vector<Sphere>& spheres, const std::vector<HalfSpace>& half_spaces,
         const Settings& s, const Eigen::VectorXd& effort, const Eigen::VectorXd& q0, ReferenceFunction reference)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const int n = static_cast<int>(q0.size());
  m.contact.setTransitionVelocity(s.transition_velocity);
  const SimTK::ContactMaterial material(s.stiffness, s.dissipation, s.static_friction, s.dynamic_friction,
                                        s.viscous_friction);
  std::vector<SimTK::MobilizedBody> bodies;
  m.servo.joints.resize(static_cast<std::size_t>(n));
  for (const Link& l : links) {
    const SimTK::Inertia inertia(l.inertia(0, 0), l.inertia(1, 1), l.inertia(2, 2), l.inertia(0, 1), l.inertia(0, 2),
                                 l.inertia(1, 2));
    const SimTK::Body::Rigid body(SimTK::MassProperties(l.mass, ToVec(l.com), inertia));
    SimTK::MobilizedBody& parent =
        l.parent < 0 ? m.matter.updGround() : bodies.at(static_cast<std::size_t>(l.parent));
    const SimTK::Transform X_PF(ToRotation(l.R_PF), ToVec(l.p_PF)), X_BM(ToRotation(l.R_BM), SimTK::Vec3(0));
    if (l.pin) {
      bodies.push_back(SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM));
      m.servo.joints.at(static_cast<std::size_t>(l.dof)) = bodies.back();
    } else {
      bodies.push_back(SimTK::MobilizedBody::Weld(parent, X_PF, body, X_BM));
    }
  }
  for (const Sphere& sp : spheres) {
    bodies.at(static_cast<std::size_t>(sp.link))
        .updBody()
        .addContactSurface(SimTK::Transform(SimTK::Rotation(), ToVec(sp.center)),
                           SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(s.radius), material));
  }
  for (const HalfSpace& h : half_spaces) {
    // A HalfSpace occupies x > 0 of its frame: x points into the solid.
    const SimTK::Rotation R(SimTK::UnitVec3(ToVec(-h.normal)), SimTK::XAxis);
    m.matter.updGround().updBody().addContactSurface(
        SimTK::Transform(R, ToVec(h.point)), SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material));
  }
  m.servo.reference = std::move(reference);
  m.servo.gravity = &m.gravity;
  m.servo.matter = &m.matter;
  m.servo.effort.assign(effort.data(), effort.data() + effort.size());
  SimTK::Force::Custom(m.forces, new ServoForce(&m.servo));

  SimTK::State state = m.system.realizeTopology();
  for (int k = 0; k < n; ++k) {
    m.servo.joints[static_cast<std::size_t>(k)].setOneQ(state, SimTK::MobilizerQIndex(0), q0[k]);
    m.servo.joints[static_cast<std::size_t>(k)].setOneU(state, SimTK::MobilizerUIndex(0), 0);
  }
  m.system.realize(state, SimTK::Stage::Position);
  // Gains from the joint-space inertia at the start.
  SimTK::Matrix M;
  m.matter.calcM(state, M);
  const double w = 2 * M_PI * s.servo_frequency;
  m.servo.computed_torque = s.computed_torque;
  m.servo.w2 = w * w;
  m.servo.two_zeta_w = 2 * s.servo_damping_ratio * w;
  for (int k = 0; k < n; ++k) {
    const int u = m.servo.joints[static_cast<std::size_t>(k)].getFirstUIndex(state);
    m.servo.kp.push_back(M(u, u) * w * w);
    m.servo.kd.push_back(2 * s.servo_damping_ratio * M(u, u) * w);
  }
  m.integrator = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(m.system);
  m.integrator->setAccuracy(s.accuracy);
  m.integrator->setMaximumStepSize(s.max_step);
  m.integrator->setInternalStepLimit(500);  // stepTo returns every 500 steps: the stop condition is asked
  m.stepper = std::make_unique<SimTK::TimeStepper>(m.system, *m.integrator);
  m.stepper->initialize(state);
}

Arm::~Arm() = default;

const std::vector<double>& Arm::kp() const { return impl_->servo.kp; }

bool Arm::StepTo(double t, Sample* sample, const std::function<bool()>& stop) {
  Impl& m = *impl_;
  while (m.stepper->stepTo(t) == SimTK::Integrator::ReachedStepLimit) {
    if (stop()) return false;
  }
  const SimTK::State& state = m.integrator->getState();
  m.system.realize(state, SimTK::Stage::Dynamics);
  const int n = static_cast<int>(m.servo.joints.size());
  sample->q.resize(n);
  for (int k = 0; k < n; ++k)
    sample->q[k] = m.servo.joints[static_cast<std::size_t>(k)].getOneQ(state, SimTK::MobilizerQIndex(0));
  sample->saturated.assign(static_cast<std::size_t>(n), 0);
  sample->tau = m.servo.Torques(state, &sample->saturated);
  sample->contact_points.clear();
  sample->forces_on_spheres.clear();
  for (int c = 0; c < m.contact.getNumContactForces(state); ++c) {
    const SimTK::ContactForce& f = m.contact.getContactForce(state, c);
    sample->contact_points.push_back(FromVec(f.getContactPoint()));
    sample->forces_on_spheres.push_back(FromVec(f.getForceOnSurface2()[1]));
  }
  return true;
}

}  // namespace mops::simbody_arm
