// Level 3's last step: plays a trajectory in a scene and says what any physics engine can say —
// where the requested frames went, which body pairs touched when (and how hard, where the engine
// knows), where every body ended, what torques the joints needed. It knows no domain: the
// environment asks for what it needs (Observation) and interprets the Rollout into its outcome.
#pragma once

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

#include "mops/plugin.hpp"
#include "mops/scene.hpp"
#include "mops/stop.hpp"
#include "mops/trajectory.hpp"

namespace mops {

enum class SimulationStatus {
  kNotSet,    ///< the simulator did not say (a failure)
  kOk,
  kDiverged,  ///< the state became non-finite or left the engine's range
  kFailed,    ///< the scene or trajectory could not be simulated (message says why)
  kStopped,   ///< the stop condition fired
};
std::string_view ToString(SimulationStatus status);

/// What to report besides the final poses of every body.
struct Observation {
  /// Frames (scene frames, bodies or robot links) whose world pose to record at every step.
  std::vector<std::string> frames;
  /// Pairs of (frame or body, body) whose contacts to report. A frame is a point: it is in contact
  /// while within the simulator's contact tolerance of the body's surface.
  std::vector<std::pair<std::string, std::string>> contact_pairs;
};

/// The poses of one observed frame, one per step of the trajectory.
struct FrameTrace {
  std::string frame;
  std::vector<Pose> poses;
};

/// The steps [first_step, last_step] during which two things touched.
struct ContactInterval {
  std::string a, b;  ///< as in Observation::contact_pairs
  int first_step = 0;
  int last_step = 0;
  std::vector<double> normal_force;  ///< N, one per step of the interval; empty when not known
};

/// What one simulation produced. Steps are those of the simulated trajectory.
struct Rollout {
  SimulationStatus status = SimulationStatus::kNotSet;
  Trajectory executed;                     ///< the joint path the robot really followed
  Eigen::VectorXd final_q;
  std::vector<Body> bodies;                ///< final poses of every scene body
  std::vector<FrameTrace> traces;          ///< one per Observation::frames, in that order
  std::vector<ContactInterval> contacts;   ///< in order of first_step
  std::vector<double> joint_torques;       ///< steps × dofs, row-major; empty when not simulated
  double max_tracking_error = 0;           ///< max |q_executed - q_planned| (rad); 0 when replayed exactly
  double seconds = 0;
  std::string message;

  /// The trace of `frame`, or nullptr.
  const FrameTrace* Trace(std::string_view frame) const;
  /// Appends `next` (simulated from where this one ended): traces, executed steps and torques are
  /// concatenated, contact intervals shifted by this rollout's steps, and an interval that reaches
  /// this rollout's last step is joined with one that starts at `next`'s first. The final state and
  /// the status become next's (a non-ok status is kept); messages are joined with " | " (at most
  /// about 4 kB).
  void Append(const Rollout& next);
};

/// Where a servoed robot is told to be while it plays a trajectory: a cubic Hermite curve through
/// `start` at t = 0 and waypoint k at (k + 1) dt, with Catmull-Rom tangents (zero at both ends),
/// held at the last waypoint afterwards. For the dynamic simulators' joint servos. `path` must
/// outlive it.
class ServoReference {
 public:
  ServoReference(const Eigen::VectorXd& start, const Trajectory& path) : start_(start), path_(path) {}
  /// Position and velocity at `time` (s).
  void At(double time, Eigen::VectorXd* q, Eigen::VectorXd* v) const;

 private:
  Eigen::VectorXd Waypoint(int k) const;
  Eigen::VectorXd Tangent(int k) const;
  Eigen::VectorXd start_;
  const Trajectory& path_;
};

/// Simulate is const and thread-safe (parallel evaluation). The base checks the trajectory's shape
/// and the observation's names, times the call, and checks a status was set.
class Simulator : public PluginObject {
 public:
  /// Simulates `trajectory` from the state of `scene` (its q and body poses).
  Rollout Simulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                   const StopCondition& stop = {}) const;
  /// Whether the simulator honours Body::held_by and Body::carried. The base fails the simulation of
  /// a scene with a held body (status kFailed, naming it) for a simulator that does not.
  virtual bool SupportsGrasps() const { return false; }

 protected:
  virtual void DoSimulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                          const StopCondition& stop, Rollout* rollout) const = 0;
};

template <>
struct PluginKindOf<Simulator> {
  static constexpr PluginKind value = PluginKind::kSimulator;
};

}  // namespace mops
