#pragma once

#include <string>
#include <vector>

namespace pats::sim {

/// \brief Measured joint state, in the layout of sensor_msgs/JointState.
/// Revolute joints in rad, rad/s, N m; the finger joints are prismatic, in m, m/s, N.
struct JointState {
  double stamp = 0.0;                 ///< simulation time (s) of the measurement
  std::vector<std::string> names;     ///< panda_joint1..7, then panda_finger_joint1..2
  std::vector<double> positions;
  std::vector<double> velocities;
  std::vector<double> efforts;        ///< actuator force acting on each joint
};

}  // namespace pats::sim
