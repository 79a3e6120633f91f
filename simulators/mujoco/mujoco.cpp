// mujoco: rigid-body dynamics with contact on MuJoCo 2.2.2 (Debian's libmujoco). The scene becomes
// an MJCF model built in memory (loaded through MuJoCo's virtual file system): the robot from its
// URDF model (links with their inertials, joints with armature and damping, collision shapes as
// geoms), every scene body as a geom (moving bodies on a free joint, mass 0 = static), and one
// motor per joint. The robot is jointed and controlled, never replayed: each joint is a PD servo on
// the planned trajectory (reference position plus a velocity feed-forward) clamped at the joint's
// effort limit, plus gravity and Coriolis compensation (MuJoCo 2.2.2 has no gravcomp); the servo's
// damping is joint damping, which the integrator treats implicitly.
//
// Contact: only the end effector (the links rigidly attached to the last moving joint's child,
// unless `contact_links` names others) touches anything; scene bodies touch each other and the end
// effector. A contact with a static body uses the static body's friction; between two moving
// bodies the larger friction wins (MuJoCo's rule).
//
// A body the robot holds (Body::held_by) does not touch the robot; a carried one is driven with
// the holding link (a grasp by attachment).
//
// After the trajectory the reference is held until every moving body is at rest (or `settle_time`
// has passed), then the final poses are read. Bodies the end effector cannot reach during a
// trajectory (its swept volume, grown transitively by how far a touched body could be carried)
// are frozen for that trajectory (mocap bodies: they block, but do not move), which is exact for
// bodies at rest and makes a push cost what one or two boxes cost (notes/simulators.md).
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "mops/error.hpp"
#include "mops/simulator.hpp"

namespace mops::simulators {
namespace {

struct MujocoOptions {
  double timestep = 0.005;
  double servo_frequency = 10;  // Hz
  double servo_damping_ratio = 1;
  double armature = 0.1;
  double joint_damping = 1;
  double robot_friction = 1.0;
  std::vector<std::string> contact_links;
  double settle_time = 1.0;
  double settle_speed = 0.002;
  bool freeze_unreachable = true;
  double freeze_margin = 0.05;
  double contact_tolerance = 0.001;
  bool elliptic_cone = true;
  bool implicit = false;

  static void Declare(OptionsDeclaration<MujocoOptions>& d) {
    d.Add("timestep", &MujocoOptions::timestep,
          "Physics step (s); each trajectory step is split into equal steps no longer than this.")
        .Above(0);
    d.Add("servo_frequency", &MujocoOptions::servo_frequency,
          "Natural frequency of each joint's servo (Hz); gains follow from the joint's inertia at mid-range.")
        .Above(0);
    d.Add("servo_damping_ratio", &MujocoOptions::servo_damping_ratio, "Damping ratio of the joint servos.").Above(0);
    d.Add("armature", &MujocoOptions::armature, "Rotor inertia added to every robot joint (kg m^2).").AtLeast(0);
    d.Add("joint_damping", &MujocoOptions::joint_damping, "Viscous damping of every robot joint (N m s/rad).").AtLeast(0);
    d.Add("robot_friction", &MujocoOptions::robot_friction, "Sliding friction of the robot's contact geoms.").Above(0);
    d.Add("contact_links", &MujocoOptions::contact_links,
          "Robot links whose collision shapes touch the scene; empty: the end effector (the links fixed to the "
          "last moving joint's child).");
    d.Add("settle_time", &MujocoOptions::settle_time,
          "After the trajectory, hold its end until every moving body is at rest, for at most this long (s).")
        .AtLeast(0);
    d.Add("settle_speed", &MujocoOptions::settle_speed,
          "A body is at rest below this speed (m/s; its angular speed times 0.1 m counts too).")
        .Above(0);
    d.Add("freeze_unreachable", &MujocoOptions::freeze_unreachable,
          "Hold bodies that nothing moving can reach during a trajectory still (exact for bodies at rest, much faster).");
    d.Add("freeze_margin", &MujocoOptions::freeze_margin,
          "How much nearer than touching a body counts as reachable (m).")
        .AtLeast(0);
    d.Add("contact_tolerance", &MujocoOptions::contact_tolerance,
          "An observed frame (a point) touches a body while within this distance of its surface (m).")
        .Above(0);
    d.Add("elliptic_cone", &MujocoOptions::elliptic_cone, "Elliptic friction cones (else pyramidal).");
    d.Add("implicit", &MujocoOptions::implicit,
          "MuJoCo's implicit integrator (2.2.2's also differentiates the Coriolis terms: a step of the arm costs "
          "~5x). Default: Euler, which integrates joint damping, the servos' damping included, implicitly.");
  }
};

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}
std::string PoseAttributes(const Pose& p) { return "pos=\"" + Vec(p.p) + "\" quat=\"" + Quat(p.R) + "\""; }

// Escapes a name for an XML attribute (names come from configs and URDF files).
std::string Xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

double BoundingRadius(const Body& b) {
  switch (b.shape) {
    case Body::Shape::kBox: return b.size.norm() / 2;
    case Body::Shape::kSphere: return b.radius;
    case Body::Shape::kCapsule: return b.radius + b.length / 2;
    case Body::Shape::kCylinder: return std::hypot(b.radius, b.length / 2);
    case Body::Shape::kPlane: return INFINITY;
  }
  return INFINITY;
}

double ShapeRadius(const CollisionShape& s) {
  switch (s.type) {
    case CollisionShape::Type::kSphere: return s.radius;
    case CollisionShape::Type::kCapsule: return s.radius + s.length / 2;
    case CollisionShape::Type::kBox: return s.size.norm() / 2;
  }
  return 0;
}

// MuJoCo reports errors through a global handler that exits the process by default: turn them
// into exceptions (a bad model or a full arena then fails one simulation, not the host).
struct ErrorHandler {
  ErrorHandler() {
    mju_user_error = [](const char* message) { throw Error(std::string("MuJoCo: ") + message); };
    mju_user_warning = [](const char*) {};
  }
};

struct CompiledModel {
  mjModel* model = nullptr;
  std::vector<int> dof_qpos, dof_dof, actuator;  // per robot dof
  std::vector<int> body_qpos, body_qvel, body_mocap;  // per scene body: -1 when none
  std::vector<std::vector<int>> body_geoms;           // per scene body
  std::vector<int> geom_body;                         // per MuJoCo geom: its scene body, or -1
  std::map<std::string, std::vector<int>> link_geoms;  // robot link -> its geoms
  std::vector<double> kp, kv, effort;
  ~CompiledModel() {
    if (model) mj_deleteModel(model);
  }
};

class Mujoco final : public Simulator {
 public:
  explicit Mujoco(const MujocoOptions& o) : o_(o) { static ErrorHandler handler; }
  bool SupportsGrasps() const override { return true; }

 protected:
  void DoSimulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                  const StopCondition& stop, Rollout* rollout) const override {
    const std::vector<int> contact_links = ContactLinks(scene.robot());
    std::vector<char> active = ActiveBodies(scene, trajectory, contact_links);
    // A frozen body that something touches wakes up: the trajectory is simulated again with it
    // moving (deterministic, and exact, since frozen bodies are at rest).
    for (;;) {
      Rollout attempt;
      if (Run(scene, trajectory, observe, stop, contact_links, &active, &attempt)) {
        *rollout = std::move(attempt);
        return;
      }
    }
  }

 private:
  // Simulates with the bodies of `active` moving; false (and `active` grown) when a frozen body was touched.
  bool Run(const Scene& scene, const Trajectory& trajectory, const Observation& observe, const StopCondition& stop,
           const std::vector<int>& contact_links, std::vector<char>* active_bodies, Rollout* rollout) const {
    const RobotModel& robot = scene.robot();
    const int n = robot.dofs();
    const std::vector<char>& active = *active_bodies;
    std::shared_ptr<const CompiledModel> cm;
    try {
      cm = Model(scene, contact_links, active);
    } catch (const Error& e) {
      rollout->status = SimulationStatus::kFailed;
      rollout->message = e.what();
      return true;
    }
    const std::pair<mjModel*, mjData*> slot = Data(cm);
    mjModel* const m = slot.first;
    mjData* const d = slot.second;

    // Initial state: the scene's q at rest, bodies where the scene has them.
    for (int k = 0; k < n; ++k) d->qpos[cm->dof_qpos[k]] = scene.q()[k];
    const std::vector<Body>& bodies = scene.bodies();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const Eigen::Quaterniond q(bodies[b].pose.R);
      double* target = nullptr;
      double* quat = nullptr;
      if (cm->body_qpos[b] >= 0) {
        target = d->qpos + cm->body_qpos[b];
        quat = target + 3;
      } else if (cm->body_mocap[b] >= 0) {
        target = d->mocap_pos + 3 * cm->body_mocap[b];
        quat = d->mocap_quat + 4 * cm->body_mocap[b];
      }
      if (target == nullptr) continue;
      for (int i = 0; i < 3; ++i) target[i] = bodies[b].pose.p[i];
      quat[0] = q.w();
      quat[1] = q.x();
      quat[2] = q.y();
      quat[3] = q.z();
    }

    const int T = trajectory.steps;
    const double dt = trajectory.dt;
    const int substeps = std::max(1, static_cast<int>(std::ceil(dt / o_.timestep - 1e-9)));
    const double h = dt / substeps;
    m->opt.timestep = h;  // this thread's copy of the model
    Eigen::VectorXd q_ref(n), v_ref(n);
    const ServoReference reference(scene.q(), trajectory);

    rollout->executed.dofs = n;
    rollout->executed.dt = dt;
    rollout->traces.resize(observe.frames.size());
    for (std::size_t i = 0; i < observe.frames.size(); ++i) rollout->traces[i].frame = observe.frames[i];
    rollout->joint_torques.reserve(static_cast<std::size_t>(T) * n);
    std::vector<int> open(observe.contact_pairs.size(), -1);
    std::vector<std::vector<double>> force(observe.contact_pairs.size());
    std::vector<int> limit_steps(static_cast<std::size_t>(n), 0);
    Eigen::VectorXd torque(n);

    auto body_pose = [&](std::size_t b) {
      Pose p = bodies[b].pose;
      const double* pos = nullptr;
      const double* quat = nullptr;
      if (cm->body_qpos[b] >= 0) {
        pos = d->qpos + cm->body_qpos[b];
        quat = pos + 3;
      } else if (cm->body_mocap[b] >= 0) {
        pos = d->mocap_pos + 3 * cm->body_mocap[b];
        quat = d->mocap_quat + 4 * cm->body_mocap[b];
      }
      if (pos != nullptr) {
        p.p = Eigen::Vector3d(pos[0], pos[1], pos[2]);
        p.R = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).normalized().toRotationMatrix();
      }
      return p;
    };
    auto current_q = [&]() {
      Eigen::VectorXd q(n);
      for (int k = 0; k < n; ++k) q[k] = d->qpos[cm->dof_qpos[k]];
      return q;
    };
    auto body_of = [&](const std::string& name) -> int {
      for (std::size_t b = 0; b < bodies.size(); ++b) {
        if (bodies[b].name == name) return static_cast<int>(b);
      }
      return -1;
    };
    auto world_pose = [&](const std::string& name, const Eigen::VectorXd& q) {
      const int b = body_of(name);
      if (b >= 0) return body_pose(static_cast<std::size_t>(b));
      for (const SceneFrame& f : scene.frames()) {
        if (f.name == name) {
          const int parent = body_of(f.parent);
          if (parent >= 0) return body_pose(static_cast<std::size_t>(parent)) * f.offset;
        }
      }
      return scene.WorldPoseAt(name, q.data());
    };
    // Geoms of an observed name: a scene body's or a robot link's; empty for a frame (a point).
    auto geoms_of = [&](const std::string& name) -> const std::vector<int>* {
      const int b = body_of(name);
      if (b >= 0) return &cm->body_geoms[static_cast<std::size_t>(b)];
      const auto it = cm->link_geoms.find(name);
      return it == cm->link_geoms.end() ? nullptr : &it->second;
    };
    std::vector<char> touching(observe.contact_pairs.size());
    std::vector<double> step_force(observe.contact_pairs.size());
    auto sample_contacts = [&](const Eigen::VectorXd& q) {
      for (std::size_t c = 0; c < observe.contact_pairs.size(); ++c) {
        const auto& [a, b] = observe.contact_pairs[c];
        const std::vector<int>* ga = geoms_of(a);
        const std::vector<int>* gb = geoms_of(b);
        if (ga == nullptr || ga->empty()) {  // a point frame against a body
          const int bi = body_of(b);
          if (bi < 0) continue;
          Body at = bodies[static_cast<std::size_t>(bi)];
          at.pose = body_pose(static_cast<std::size_t>(bi));
          if (PointBodySignedDistance(at, world_pose(a, q).p, nullptr) <= o_.contact_tolerance) touching[c] = 1;
          continue;
        }
        if (gb == nullptr) continue;
        for (int i = 0; i < d->ncon; ++i) {
          const mjContact& con = d->contact[i];
          const bool ab = std::count(ga->begin(), ga->end(), con.geom1) && std::count(gb->begin(), gb->end(), con.geom2);
          const bool ba = std::count(ga->begin(), ga->end(), con.geom2) && std::count(gb->begin(), gb->end(), con.geom1);
          if (!ab && !ba) continue;
          mjtNum f[6];
          mj_contactForce(m, d, i, f);
          touching[c] = 1;
          step_force[c] += std::abs(f[0]);
        }
      }
    };

    // Carried bodies: each keeps its pose relative to the link holding it, driven on its free joint
    // before every step with the velocity of its last move (so contacts see it moving).
    struct Carried {
      std::size_t body;
      std::string link;
      Pose relative, last;
    };
    std::vector<Carried> carried;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (!bodies[b].carried || bodies[b].held_by.empty() || cm->body_qpos[b] < 0) continue;
      const Pose link = scene.WorldPose(bodies[b].held_by);
      carried.push_back({b, bodies[b].held_by, link.Inverse() * bodies[b].pose, bodies[b].pose});
    }
    auto drive_carried = [&](double h_step) {
      if (carried.empty()) return;
      const Eigen::VectorXd q = current_q();
      for (Carried& c : carried) {
        const Pose at = scene.WorldPoseAt(c.link, q.data()) * c.relative;
        double* pos = d->qpos + cm->body_qpos[c.body];
        double* vel = d->qvel + cm->body_qvel[c.body];
        const Eigen::Quaterniond quat(at.R);
        for (int i = 0; i < 3; ++i) pos[i] = at.p[i];
        pos[3] = quat.w();
        pos[4] = quat.x();
        pos[5] = quat.y();
        pos[6] = quat.z();
        const Eigen::Vector3d v = (at.p - c.last.p) / h_step;
        const Eigen::AngleAxisd turn(at.R * c.last.R.transpose());  // world frame
        const Eigen::Vector3d w = at.R.transpose() * (turn.axis() * (turn.angle() / h_step));  // free joints: local
        for (int i = 0; i < 3; ++i) {
          vel[i] = v[i];
          vel[3 + i] = w[i];
        }
        c.last = at;
      }
    };

    bool woke = false;
    std::vector<char> saturated(static_cast<std::size_t>(n), 0);
    auto physics_step = [&](double time) {
      reference.At(time, &q_ref, &v_ref);
      drive_carried(m->opt.timestep);
      mj_step1(m, d);
      // The servo torque kp (q_ref - q) + kv (v_ref - v), clamped at the joint's effort. Unclamped,
      // its damping part is joint damping (the integrators treat it implicitly) and the motor gives
      // the rest; clamped, the motor gives the limit and only the joint's own damping remains.
      for (int k = 0; k < n; ++k) {
        const int dof = cm->dof_dof[k];
        const double q = d->qpos[cm->dof_qpos[k]], v = d->qvel[dof];
        const double servo = cm->kp[k] * (q_ref[k] - q) + cm->kv[k] * (v_ref[k] - v);
        saturated[k] = std::abs(servo) > cm->effort[k];
        if (saturated[k]) {
          m->dof_damping[dof] = o_.joint_damping;
          d->ctrl[cm->actuator[k]] = std::copysign(cm->effort[k], servo);
        } else {
          m->dof_damping[dof] = o_.joint_damping + cm->kv[k];
          d->ctrl[cm->actuator[k]] = cm->kp[k] * (q_ref[k] - q) + cm->kv[k] * v_ref[k];
        }
        d->qfrc_applied[dof] = d->qfrc_bias[dof];  // gravity and Coriolis compensation
      }
      mj_step2(m, d);
      for (int c = 0; c < d->ncon; ++c) {
        for (int g : {d->contact[c].geom1, d->contact[c].geom2}) {
          const int b = cm->geom_body[static_cast<std::size_t>(g)];
          if (b >= 0 && cm->body_mocap[static_cast<std::size_t>(b)] >= 0) {
            (*active_bodies)[static_cast<std::size_t>(b)] = 1;
            woke = true;
          }
        }
      }
      for (int k = 0; k < n; ++k) {
        const double f = d->actuator_force[cm->actuator[k]];
        const double damping = saturated[k] ? 0.0 : -cm->kv[k] * d->qvel[cm->dof_dof[k]];
        torque[k] = f + damping + d->qfrc_applied[cm->dof_dof[k]];
        if (saturated[k]) ++limit_steps[static_cast<std::size_t>(k)];
      }
      for (int i = 0; i < m->nq; ++i) {
        if (!std::isfinite(d->qpos[i])) return false;
      }
      return d->warning[mjWARN_BADQACC].number == 0;
    };

    double time = 0;
    double max_error = 0;
    for (int t = 0; t < T; ++t) {
      std::fill(touching.begin(), touching.end(), 0);
      std::fill(step_force.begin(), step_force.end(), 0.0);
      for (int s = 0; s < substeps; ++s) {
        const bool fine = physics_step(time);
        if (woke) return false;
        if (!fine) {
          rollout->status = SimulationStatus::kDiverged;
          rollout->message = "the simulation diverged at step " + std::to_string(t);
          return true;
        }
        time = t * dt + (s + 1) * h;
        sample_contacts(current_q());
      }
      if (stop.StopRequested()) {
        rollout->status = SimulationStatus::kStopped;
        rollout->message = "stopped at step " + std::to_string(t);
        return true;
      }
      const Eigen::VectorXd q = current_q();
      rollout->executed.q.insert(rollout->executed.q.end(), q.data(), q.data() + n);
      ++rollout->executed.steps;
      max_error = std::max(max_error, (q - Eigen::Map<const Eigen::VectorXd>(trajectory.row(t), n)).cwiseAbs().maxCoeff());
      rollout->joint_torques.insert(rollout->joint_torques.end(), torque.data(), torque.data() + n);
      for (std::size_t i = 0; i < observe.frames.size(); ++i) rollout->traces[i].poses.push_back(world_pose(observe.frames[i], q));
      for (std::size_t c = 0; c < observe.contact_pairs.size(); ++c) {
        if (touching[c]) {
          if (open[c] < 0) open[c] = t;
          force[c].push_back(step_force[c] / substeps);
        } else if (open[c] >= 0) {
          Close(observe.contact_pairs[c], open[c], t - 1, &force[c], rollout);
          open[c] = -1;
        }
      }
    }
    for (std::size_t c = 0; c < observe.contact_pairs.size(); ++c) {
      if (open[c] >= 0) Close(observe.contact_pairs[c], open[c], T - 1, &force[c], rollout);
    }
    // Settle: hold the end until the moving bodies are at rest.
    const int settle_steps = static_cast<int>(std::ceil(o_.settle_time / h - 1e-9));
    for (int s = 0; s < settle_steps; ++s) {
      bool resting = true;
      for (std::size_t b = 0; b < bodies.size() && resting; ++b) {
        if (cm->body_qpos[b] < 0) continue;
        const double* v = d->qvel + cm->body_qvel[b];
        const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        const double spin = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]) * 0.1;
        resting = speed < o_.settle_speed && spin < o_.settle_speed;
      }
      if (resting && s > 0) break;
      const bool fine = physics_step(T * dt + s * h);
      if (woke) return false;
      if (!fine) {
        rollout->status = SimulationStatus::kDiverged;
        rollout->message = "the simulation diverged while settling";
        return true;
      }
      if (s % 64 == 0 && stop.StopRequested()) {
        rollout->status = SimulationStatus::kStopped;
        rollout->message = "stopped while settling";
        return true;
      }
    }
    std::sort(rollout->contacts.begin(), rollout->contacts.end(),
              [](const ContactInterval& x, const ContactInterval& y) { return x.first_step < y.first_step; });
    drive_carried(h);  // where the hand holds them now
    rollout->final_q = current_q();
    rollout->bodies = bodies;
    for (std::size_t b = 0; b < bodies.size(); ++b) rollout->bodies[b].pose = body_pose(b);
    rollout->max_tracking_error = max_error;
    std::string limits;
    for (int k = 0; k < n; ++k) {
      if (limit_steps[static_cast<std::size_t>(k)] > 0) {
        limits += (limits.empty() ? "" : ", ") + robot.DofJoint(k).name;
      }
    }
    if (!limits.empty()) rollout->message = "torque limit reached: " + limits;
    rollout->status = SimulationStatus::kOk;
    return true;
  }

  static void Close(const std::pair<std::string, std::string>& pair, int first, int last, std::vector<double>* force,
                    Rollout* rollout) {
    ContactInterval c{pair.first, pair.second, first, last, {}};
    c.normal_force.swap(*force);
    rollout->contacts.push_back(std::move(c));
  }

  // The links whose shapes touch the scene: the option's, else the end effector.
  std::vector<int> ContactLinks(const RobotModel& robot) const {
    std::vector<int> links;
    if (!o_.contact_links.empty()) {
      for (const std::string& name : o_.contact_links) links.push_back(robot.LinkIndex(name));
      return links;
    }
    return robot.EndEffectorLinks();
  }

  // Which moving bodies may move. The end effector's shapes sweep a tube over the trajectory (the
  // steps where they are low enough to touch a body); a body is reachable when it comes within
  // reach of that tube, and a body it could push along is reachable in turn: a body carried by the
  // hand stays within its own diameter of the hand, so a chain of bodies reaches the tube's
  // distance plus the diameters along the chain. Bodies nothing can reach are frozen.
  std::vector<char> ActiveBodies(const Scene& scene, const Trajectory& trajectory, const std::vector<int>& links) const {
    const std::vector<Body>& bodies = scene.bodies();
    std::vector<char> movable(bodies.size(), 0);
    double top = -INFINITY;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      movable[b] = bodies[b].mass > 0 && bodies[b].shape != Body::Shape::kPlane;
      if (movable[b]) top = std::max(top, bodies[b].pose.p.z() + BoundingRadius(bodies[b]));
    }
    if (!o_.freeze_unreachable) return movable;
    bool carrying = false;
    for (const Body& b : bodies) carrying |= b.carried;
    if (carrying) return movable;  // what a carried body sweeps is not in the hand's tube
    const RobotModel& robot = scene.robot();
    // Distance from each body's centre to the tube (its shapes' surfaces), over the low steps.
    std::vector<double> distance(bodies.size(), INFINITY);
    std::vector<Eigen::Vector3d> previous;
    for (int t = -1; t < trajectory.steps; ++t) {
      const double* q = t < 0 ? scene.q().data() : trajectory.row(t);
      const double* q_next = t + 1 < trajectory.steps ? trajectory.row(t + 1) : q;
      for (int link : links) {
        const Pose pose = scene.WorldPoseAt(robot.links()[link].name, q);
        const Pose next = scene.WorldPoseAt(robot.links()[link].name, q_next);
        for (const CollisionShape& s : robot.links()[link].collisions) {
          const Eigen::Vector3d c = pose * s.origin.p;
          const double r = ShapeRadius(s) + (next * s.origin.p - c).norm();  // covers the way to the next step
          if (c.z() - r > top + o_.freeze_margin) continue;
          for (std::size_t b = 0; b < bodies.size(); ++b) {
            if (movable[b]) distance[b] = std::min(distance[b], (bodies[b].pose.p - c).norm() - r);
          }
        }
      }
    }
    std::vector<char> active(bodies.size(), 0);
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      active[b] = movable[b] && (distance[b] < BoundingRadius(bodies[b]) + o_.freeze_margin || !bodies[b].held_by.empty());
    }
    return active;
  }

  std::string Mjcf(const Scene& scene, const std::vector<int>& contact_links, const std::vector<char>& active) const {
    const RobotModel& robot = scene.robot();
    std::ostringstream x;
    x << "<mujoco model=\"mops\">\n<compiler angle=\"radian\" autolimits=\"true\"/>\n"
      << "<option timestep=\"" << Num(o_.timestep) << "\" integrator=\"" << (o_.implicit ? "implicit" : "Euler") << "\" cone=\""
      << (o_.elliptic_cone ? "elliptic" : "pyramidal") << "\"/>\n"
      << "<worldbody>\n";
    auto geom = [&](const std::string& type, const std::string& size, const Pose& at, double friction, int contype,
                    int conaffinity, int priority, const Eigen::Vector3d& rgb, const std::string& extra) {
      x << "<geom type=\"" << type << "\" size=\"" << size << "\" " << PoseAttributes(at) << " friction=\""
        << Num(friction) << " 0.005 0.0001\" contype=\"" << contype << "\" conaffinity=\"" << conaffinity
        << "\" priority=\"" << priority << "\" rgba=\"" << Vec(rgb) << " 1\" " << extra << "/>\n";
    };
    auto robot_shape = [&](const CollisionShape& s, bool touches) {
      const int ct = touches ? 2 : 0;
      const std::string mass = "mass=\"0\"";
      switch (s.type) {
        case CollisionShape::Type::kSphere:
          geom("sphere", Num(s.radius), s.origin, o_.robot_friction, ct, 0, 0, {0.8, 0.8, 0.8}, mass);
          break;
        case CollisionShape::Type::kCapsule:
          geom("capsule", Num(s.radius) + " " + Num(s.length / 2), s.origin, o_.robot_friction, ct, 0, 0, {0.8, 0.8, 0.8}, mass);
          break;
        case CollisionShape::Type::kBox:
          geom("box", Vec(s.size / 2), s.origin, o_.robot_friction, ct, 0, 0, {0.8, 0.8, 0.8}, mass);
          break;
      }
    };
    // The robot: nested bodies from the root link.
    int root = -1;
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      if (robot.links()[l].parent_joint < 0) {
        if (root >= 0) throw Error("the robot has two root links");
        root = static_cast<int>(l);
      }
    }
    std::function<void(int, const Pose&, const RobotJoint*)> link = [&](int l, const Pose& at, const RobotJoint* joint) {
      const RobotLink& rl = robot.links()[static_cast<std::size_t>(l)];
      x << "<body name=\"" << Xml(rl.name) << "\" " << PoseAttributes(at) << ">\n";
      if (joint != nullptr) {
        x << "<joint name=\"" << Xml(joint->name) << "\" type=\""
          << (joint->type == RobotJoint::Type::kPrismatic ? "slide" : "hinge") << "\" axis=\"" << Vec(joint->axis)
          << "\" armature=\"" << Num(o_.armature) << "\" damping=\"" << Num(o_.joint_damping) << "\"";
        if (std::isfinite(joint->lower) && std::isfinite(joint->upper)) x << " range=\"" << Num(joint->lower) << " " << Num(joint->upper) << "\"";
        x << "/>\n";
      }
      if (rl.inertial.mass > 0) {
        const Eigen::Matrix3d I = rl.inertial.origin.R * rl.inertial.inertia * rl.inertial.origin.R.transpose();
        x << "<inertial pos=\"" << Vec(rl.inertial.origin.p) << "\" mass=\"" << Num(rl.inertial.mass) << "\" fullinertia=\""
          << Num(I(0, 0)) << " " << Num(I(1, 1)) << " " << Num(I(2, 2)) << " " << Num(I(0, 1)) << " " << Num(I(0, 2)) << " "
          << Num(I(1, 2)) << "\"/>\n";
      } else if (joint != nullptr) {
        throw Error("robot link '" + rl.name + "' moves but has no <inertial>: a dynamic simulator needs its mass");
      }
      const bool touches = std::count(contact_links.begin(), contact_links.end(), l) > 0;
      for (const CollisionShape& s : rl.collisions) robot_shape(s, touches);
      for (const RobotJoint& j : robot.joints()) {
        if (j.parent != l) continue;
        Pose child = j.origin;
        const RobotJoint* moving = nullptr;
        if (j.type != RobotJoint::Type::kFixed) {
          if (j.dof >= 0) {
            moving = &j;
          } else {  // frozen, or mimicking a frozen joint: a fixed offset
            double v = j.frozen_value;
            if (j.mimic >= 0) {
              const RobotJoint& leader = robot.joints()[static_cast<std::size_t>(j.mimic)];
              if (leader.dof >= 0) throw Error("joint '" + j.name + "' mimics a moving joint, which mujoco does not support");
              v = j.mimic_multiplier * leader.frozen_value + j.mimic_offset;
            }
            if (j.type == RobotJoint::Type::kPrismatic) {
              child.p += child.R * (j.axis * v);
            } else {
              child.R = child.R * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
            }
          }
        }
        link(j.child, child, moving);
      }
      x << "</body>\n";
    };
    link(root, scene.base(), nullptr);
    // Scene bodies.
    const std::vector<Body>& bodies = scene.bodies();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const Body& body = bodies[b];
      std::string type, size;
      switch (body.shape) {
        case Body::Shape::kBox: type = "box"; size = Vec(body.size / 2); break;
        case Body::Shape::kSphere: type = "sphere"; size = Num(body.radius); break;
        case Body::Shape::kCapsule: type = "capsule"; size = Num(body.radius) + " " + Num(body.length / 2); break;
        case Body::Shape::kCylinder: type = "cylinder"; size = Num(body.radius) + " " + Num(body.length / 2); break;
        case Body::Shape::kPlane: type = "plane"; size = "0 0 1"; break;
      }
      const bool moving = body.mass > 0 && body.shape != Body::Shape::kPlane;
      if (!moving) {  // static: a world geom at its pose; its friction decides its contacts
        geom(type, size, body.pose, body.friction, 4, 3, 1, body.color, "name=\"" + Xml(body.name) + "\"");
        continue;
      }
      x << "<body name=\"" << Xml(body.name) << "\"" << (active[b] ? "" : " mocap=\"true\"") << ">\n";
      if (active[b]) x << "<freejoint name=\"" << Xml(body.name) << "\"/>\n";
      // A frozen body touches what moves (the hand, moving bodies), not the static world; a held
      // body does not touch the robot (conaffinity without the robot's bit 2).
      geom(type, size, Pose{}, body.friction, active[b] ? 1 : 0, body.held_by.empty() ? 3 : 1, 0, body.color,
           "mass=\"" + Num(body.mass) + "\"");
      x << "</body>\n";
    }
    x << "</worldbody>\n<actuator>\n";
    for (int k = 0; k < robot.dofs(); ++k) {
      const RobotJoint& j = robot.DofJoint(k);
      x << "<motor name=\"" << Xml(j.name) << "\" joint=\"" << Xml(j.name) << "\"/>\n";
    }
    x << "</actuator>\n</mujoco>\n";
    return x.str();
  }

  std::shared_ptr<const CompiledModel> Model(const Scene& scene, const std::vector<int>& contact_links,
                                             const std::vector<char>& active) const {
    const std::string xml = Mjcf(scene, contact_links, active);
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(xml); it != cache_.end()) return it->second;
    if (cache_.size() >= 256) cache_.clear();
    auto cm = std::make_shared<CompiledModel>();
    {
      auto vfs = std::make_unique<mjVFS>();  // ~2 MB: never on the stack
      mj_defaultVFS(vfs.get());
      if (mj_makeEmptyFileVFS(vfs.get(), "scene.xml", static_cast<int>(xml.size())) != 0) throw Error("MuJoCo: VFS full");
      const int index = mj_findFileVFS(vfs.get(), "scene.xml");
      std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
      char error[1000] = "";
      cm->model = mj_loadXML("scene.xml", vfs.get(), error, sizeof error);
      mj_deleteVFS(vfs.get());
      if (cm->model == nullptr) throw Error(std::string("MuJoCo could not load the scene: ") + error);
    }
    mjModel* m = cm->model;
    const RobotModel& robot = scene.robot();
    const int n = robot.dofs();
    for (int k = 0; k < n; ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, robot.DofJoint(k).name.c_str());
      cm->dof_qpos.push_back(m->jnt_qposadr[j]);
      cm->dof_dof.push_back(m->jnt_dofadr[j]);
      cm->actuator.push_back(mj_name2id(m, mjOBJ_ACTUATOR, robot.DofJoint(k).name.c_str()));
      cm->effort.push_back(std::isfinite(robot.DofJoint(k).effort) ? robot.DofJoint(k).effort : INFINITY);
    }
    for (const RobotLink& l : robot.links()) {
      const int id = mj_name2id(m, mjOBJ_BODY, l.name.c_str());
      std::vector<int>& geoms = cm->link_geoms[l.name];
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] == id && (m->geom_contype[g] | m->geom_conaffinity[g])) geoms.push_back(g);
      }
    }
    for (const Body& body : scene.bodies()) {
      const int id = mj_name2id(m, mjOBJ_BODY, body.name.c_str());
      std::vector<int> geoms;
      if (id >= 0) {
        for (int g = 0; g < m->ngeom; ++g) {
          if (m->geom_bodyid[g] == id) geoms.push_back(g);
        }
      } else {
        geoms.push_back(mj_name2id(m, mjOBJ_GEOM, body.name.c_str()));
      }
      cm->body_geoms.push_back(geoms);
      cm->geom_body.resize(static_cast<std::size_t>(m->ngeom), -1);
      for (int g : geoms) {
        if (g >= 0) cm->geom_body[static_cast<std::size_t>(g)] = static_cast<int>(cm->body_geoms.size()) - 1;
      }
      const int joint = id >= 0 ? mj_name2id(m, mjOBJ_JOINT, body.name.c_str()) : -1;
      cm->body_qpos.push_back(joint >= 0 ? m->jnt_qposadr[joint] : -1);
      cm->body_qvel.push_back(joint >= 0 ? m->jnt_dofadr[joint] : -1);
      cm->body_mocap.push_back(id >= 0 && joint < 0 ? m->body_mocapid[id] : -1);
    }
    // Servo gains from each joint's inertia at mid-range (the diagonal of the mass matrix there,
    // armature included): kp = I w^2, kv = 2 zeta I w.
    mjData* d = mj_makeData(m);
    for (int k = 0; k < n; ++k) {
      const RobotJoint& j = robot.DofJoint(k);
      d->qpos[cm->dof_qpos[k]] = std::isfinite(j.lower + j.upper) ? (j.lower + j.upper) / 2 : 0;
    }
    mj_forward(m, d);
    std::vector<mjtNum> M(static_cast<std::size_t>(m->nv) * m->nv);
    mj_fullM(m, M.data(), d->qM);
    mj_deleteData(d);
    const double w = 2 * std::numbers::pi * o_.servo_frequency;
    for (int k = 0; k < n; ++k) {
      const int dof = cm->dof_dof[k];
      const double inertia = M[static_cast<std::size_t>(dof) * m->nv + dof];
      cm->kp.push_back(inertia * w * w);
      cm->kv.push_back(2 * o_.servo_damping_ratio * inertia * w);
    }
    cache_.emplace(xml, cm);
    return cm;
  }

  // mj_resetData's state without clearing the whole arena (which costs more than a push).
  static void Reset(const mjModel* m, mjData* d) {
    d->time = 0;
    mju_copy(d->qpos, m->qpos0, m->nq);
    mju_zero(d->qvel, m->nv);
    mju_zero(d->qacc_warmstart, m->nv);
    mju_zero(d->qfrc_applied, m->nv);
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    if (m->na) mju_zero(d->act, m->na);
    if (m->nu) mju_zero(d->ctrl, m->nu);
    for (int i = 0; i < m->nbody; ++i) {
      const int id = m->body_mocapid[i];
      if (id >= 0) {
        mju_copy3(d->mocap_pos + 3 * id, m->body_pos + 3 * i);
        mju_copy4(d->mocap_quat + 4 * id, m->body_quat + 4 * i);
      }
    }
    for (int i = 0; i < mjNWARNING; ++i) d->warning[i].number = d->warning[i].lastinfo = 0;
    d->ncon = 0;
    d->ne = d->nf = d->nefc = 0;
  }

  // This thread's copy of `cm`'s model and its data (making an mjData is not free; the copy lets
  // each simulation set its own timestep).
  static std::pair<mjModel*, mjData*> Data(const std::shared_ptr<const CompiledModel>& cm) {
    struct Slot {
      std::shared_ptr<const CompiledModel> source;
      mjModel* model = nullptr;
      mjData* data = nullptr;
      Slot() = default;
      Slot(const Slot&) = delete;
      Slot& operator=(const Slot&) = delete;
      ~Slot() {
        if (data) mj_deleteData(data);
        if (model) mj_deleteModel(model);
      }
    };
    thread_local std::unordered_map<const CompiledModel*, std::unique_ptr<Slot>> slots;
    auto it = slots.find(cm.get());
    if (it == slots.end() || it->second->source != cm) {
      if (slots.size() >= 64) slots.clear();
      auto slot = std::make_unique<Slot>();
      slot->source = cm;
      slot->model = mj_copyModel(nullptr, cm->model);
      slot->data = mj_makeData(slot->model);
      it = slots.insert_or_assign(cm.get(), std::move(slot)).first;
    }
    Reset(it->second->model, it->second->data);
    return {it->second->model, it->second->data};
  }

  MujocoOptions o_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, std::shared_ptr<const CompiledModel>> cache_;
};

}  // namespace
}  // namespace mops::simulators

MOPS_PLUGIN(mops::Simulator, "mujoco",
            "Rigid-body dynamics with contact on MuJoCo 2.2.2: a servoed, torque-limited robot and moving bodies",
            mops::simulators::Mujoco, mops::simulators::MujocoOptions)
