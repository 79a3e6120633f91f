// The robot of both domains: the Franka Panda of assets/robots/panda, where the reference puts it.
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <string>

#include "mops/robot_model.hpp"

namespace mops {

/// Path of a file under the project's assets: $MOPS_ASSETS_DIR, else <prefix>/share/mops/assets
/// next to the framework library, else the source tree's assets/.
std::filesystem::path AssetPath(const std::string& relative);

/// The Panda of assets/robots/panda/panda.urdf with its fingers held at 0.01 m (7 joints).
std::shared_ptr<const RobotModel> LoadPanda();

/// The reference's base pose (0, -0.2, 0.65), rotated +90° about z, and home configuration.
Pose PandaBase();
Eigen::VectorXd PandaHome();

}  // namespace mops
