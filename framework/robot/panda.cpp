#include "mops/panda.hpp"

#include <boost/dll/runtime_symbol_info.hpp>

#include <cmath>
#include <cstdlib>

namespace mops {
namespace fs = std::filesystem;

fs::path AssetPath(const std::string& relative) {
  if (const char* env = std::getenv("MOPS_ASSETS_DIR"); env != nullptr && *env) return fs::path(env) / relative;
  std::error_code ec;
  const fs::path library = boost::dll::this_line_location(ec);
  const fs::path installed = library.parent_path().parent_path() / "share" / "mops" / "assets" / relative;
  if (fs::exists(installed)) return installed;
  return fs::path(MOPS_SOURCE_ASSETS_DIR) / relative;
}

std::shared_ptr<const RobotModel> LoadPanda() {
  auto model = std::make_shared<RobotModel>(RobotModel::FromUrdfFile(AssetPath("robots/panda/panda.urdf")));
  model->Freeze("panda_finger_joint1", 0.01);
  return model;
}

Pose PandaBase() { return PoseFromXyzRpy({0, -0.2, 0.65}, {0, 0, M_PI / 2}); }

Eigen::VectorXd PandaHome() {
  Eigen::VectorXd q(7);
  q << 0, -0.5, 0, -2, 0, 2, -0.5;
  return q;
}

}  // namespace mops
