#include "pats/motion/robot_configs.hpp"

namespace pats::motion {

namespace {
// The iiwa has no acceleration limits in its URDF; a conservative value for planning.
constexpr double kIiwaDefaultAcceleration = 1.5;  // rad/s²
}  // namespace

ArmModelConfig pandaConfig(const std::string& robotsDir) {
  const std::string dir = robotsDir + "/franka_panda";
  ArmModelConfig c;
  c.urdfPath = dir + "/urdf/panda.urdf";
  c.srdfPath = dir + "/srdf/panda.srdf";
  c.meshUriPrefixes = {{"package://moveit_resources_panda_description/", dir + "/"}};
  c.baseLink = "panda_link0";
  c.tipLink = "panda_hand";
  c.tcpOffset = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, kPandaTcpOffset));
  c.limitFiles = {dir + "/franka_ros_xacro/robots/panda/joint_limits.yaml",
                  dir + "/config/moveit_joint_limits.yaml"};
  c.limitFileJointPrefix = "panda_";
  return c;
}

ArmModelConfig iiwaConfig(const std::string& robotsDir) {
  const std::string dir = robotsDir + "/kuka_iiwa14_r820";
  ArmModelConfig c;
  c.urdfPath = dir + "/urdf/lbr_iiwa_14_r820.urdf";
  // The URDF names meshes/lbr_iiwa_14_r820/collision/…; the data folder keeps meshes/collision/….
  c.meshUriPrefixes = {{"package://kuka_lbr_iiwa_support/meshes/lbr_iiwa_14_r820/", dir + "/meshes/"}};
  c.baseLink = "base_link";
  c.tipLink = "tool0";
  c.defaultMaxAcceleration = kIiwaDefaultAcceleration;
  return c;
}

}  // namespace pats::motion
