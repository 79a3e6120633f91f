// kinematic: plays the solved trajectory exactly as commanded (no dynamics, nothing but the robot
// and the bodies it carries moves). It traces the requested frames at every step and reports a (frame, body) pair in contact
// while the frame's point is within `contact_tolerance` of the body's surface (signed distance);
// contact forces are not known.
#include <algorithm>
#include <cmath>

#include "mops/error.hpp"
#include "mops/simulator.hpp"

namespace mops::simulators {
namespace {

struct KinematicOptions {
  double contact_tolerance = 0.0005;

  static void Declare(OptionsDeclaration<KinematicOptions>& d) {
    d.Add("contact_tolerance", &KinematicOptions::contact_tolerance,
          "A frame touches a body while it is within this distance of the body's surface (m).")
        .Above(0);
  }
};

class Kinematic final : public Simulator {
 public:
  explicit Kinematic(const KinematicOptions& o) : o_(o) {}
  bool SupportsGrasps() const override { return true; }

 protected:
  void DoSimulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                  const StopCondition& stop, Rollout* rollout) const override {
    rollout->executed = trajectory;
    rollout->bodies = scene.bodies();
    rollout->final_q = trajectory.empty() ? scene.q()
                                          : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                                trajectory.row(trajectory.steps - 1), trajectory.dofs));
    // A carried body keeps its pose relative to the link that holds it.
    for (Body& body : rollout->bodies) {
      if (body.held_by.empty() || !body.carried) continue;
      const Pose relative = scene.WorldPose(body.held_by).Inverse() * body.pose;
      body.pose = scene.WorldPoseAt(body.held_by, rollout->final_q.data()) * relative;
    }
    for (const std::string& frame : observe.frames) {
      FrameTrace trace{frame, {}};
      trace.poses.reserve(static_cast<std::size_t>(trajectory.steps));
      for (int t = 0; t < trajectory.steps; ++t) trace.poses.push_back(scene.WorldPoseAt(frame, trajectory.row(t)));
      rollout->traces.push_back(std::move(trace));
      if (stop.StopRequested()) {
        rollout->status = SimulationStatus::kStopped;
        rollout->message = "stopped while tracing '" + frame + "'";
        return;
      }
    }
    for (const auto& [a, b] : observe.contact_pairs) {
      const Body& body = scene.body(b);
      bool a_is_body = false;
      for (const Body& other : scene.bodies()) a_is_body |= other.name == a;
      if (a_is_body) continue;  // bodies do not move here: a resting contact is not reported
      int start = -1;
      for (int t = 0; t <= trajectory.steps; ++t) {
        bool touching = false;
        if (t < trajectory.steps) {
          const Eigen::Vector3d p = scene.WorldPoseAt(a, trajectory.row(t)).p;
          touching = PointBodySignedDistance(body, p, nullptr) <= o_.contact_tolerance;
        }
        if (touching && start < 0) start = t;
        if (!touching && start >= 0) {
          rollout->contacts.push_back(ContactInterval{a, b, start, t - 1, {}});
          start = -1;
        }
      }
    }
    std::sort(rollout->contacts.begin(), rollout->contacts.end(),
              [](const ContactInterval& x, const ContactInterval& y) { return x.first_step < y.first_step; });
    rollout->status = SimulationStatus::kOk;
  }

 private:
  KinematicOptions o_;
};

}  // namespace
}  // namespace mops::simulators

MOPS_PLUGIN(mops::Simulator, "kinematic", "Plays the trajectory as commanded; traces frames, point-body contacts",
            mops::simulators::Kinematic, mops::simulators::KinematicOptions)
