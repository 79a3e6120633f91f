// The pushing domain's scenes (shared/reference/mops-reference.md §3): a Panda at the edge of a
// table whose top is at z 0.65, six blocks (circle and line tasks) or a red block, a wall and a
// transparent target marker (wall task). Facts are the reference's; the blocks rest on the table
// unless `reference_compat` drops them from z 0.7 as the reference does.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "mops/program.hpp"
#include "mops/scene.hpp"

namespace mops::push {

inline constexpr double kTableTop = 0.65;
inline constexpr const char* kTable = "table";
inline constexpr const char* kTarget = "target_pose";
inline constexpr const char* kGripper = "panda_tcp";  ///< the point between the fingertips (the reference's l_gripper)

enum class SceneKind { kBlocks, kWall };

/// A body as the LLM and programs see it (the reference's Frame): the corner radius of its box
/// and its colour; markers (no contact, no mass) are listed too.
struct PushFrameInfo {
  std::string name;
  double corner_radius = 0;
  double alpha = 1;
  bool marker = false;
};

struct PushScene {
  Scene scene;
  std::vector<PushFrameInfo> frames;  ///< the reference's relevant_frames, in its order
  /// Markers (the wall task's target): pose, size and colour; they are not bodies of the scene.
  std::vector<Body> markers;
};

/// Builds a scene. `reference_compat`: the blocks start at z 0.7 (2–2.5 cm above the table).
PushScene BuildScene(SceneKind kind, bool reference_compat);

/// Euler angles (intrinsic x-y-z, as rowan's "xyz") of a rotation.
Eigen::Vector3d EulerXyz(const Eigen::Matrix3d& R);

/// The frames programs receive: full-precision poses, size [sx, sy, sz, corner radius], colour as
/// bytes (x 255, truncated), for `bodies` (scene bodies and markers by name).
std::vector<ProgramFrame> ProgramFrames(const std::vector<PushFrameInfo>& frames, const std::vector<Body>& bodies);

/// The state text given to the LLM: PushState(frames=[Frame(name='block0', x_pos=0.03, …), …]) with
/// every number rounded to 2 decimals (half to even, as numpy) and colours as bytes.
std::string StateText(const std::vector<ProgramFrame>& frames);

/// A number as Python prints a float: the shortest text that reads back, with ".0" when integral.
std::string PythonFloat(double v);

}  // namespace mops::push
