#pragma once
// Ready-made ArmModelConfigs for the two arms in the shared data (../shared/data/robots/).

#include <string>

#include "pats/motion/arm_model.hpp"

namespace pats::motion {

/// \brief Panda TCP: 0.1034 m past panda_hand along its z axis (franka_ros `tcp_xyz`).
inline constexpr double kPandaTcpOffset = 0.1034;

/// \brief Franka Emika Panda from `<robotsDir>/franka_panda/`: chain panda_link0 → panda_hand,
/// TCP 0.1034 m further, official joint limits (franka_ros joint_limits.yaml), MoveIt's
/// acceleration limits, the SRDF's self-collision exemptions.
[[nodiscard]] ArmModelConfig pandaConfig(const std::string& robotsDir);

/// \brief KUKA LBR iiwa 14 R820 from `<robotsDir>/kuka_iiwa14_r820/`: chain base_link → tool0,
/// URDF limits, no SRDF (adjacent links exempt only).
[[nodiscard]] ArmModelConfig iiwaConfig(const std::string& robotsDir);

}  // namespace pats::motion
