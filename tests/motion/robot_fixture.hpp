#pragma once
// Test helper: the shared robot descriptions, skipped with a message when absent.

#include <filesystem>
#include <memory>

#include <gtest/gtest.h>

#include "pats/motion/arm_model.hpp"
#include "pats/motion/robot_configs.hpp"

namespace pats::motion::test {

inline std::string robotsDir() { return std::string(PATS_SHARED_DATA_DIR) + "/robots"; }
inline bool haveRobots() { return std::filesystem::exists(robotsDir() + "/franka_panda/urdf/panda.urdf"); }

#define PATS_REQUIRE_ROBOTS()                                                              \
  if (!::pats::motion::test::haveRobots())                                                 \
  GTEST_SKIP() << "shared robot data not found under " << ::pats::motion::test::robotsDir()

inline std::shared_ptr<const ArmModel> panda() {
  static auto model = ArmModel::load(pandaConfig(robotsDir()));
  return model;
}
inline std::shared_ptr<const ArmModel> iiwa() {
  static auto model = ArmModel::load(iiwaConfig(robotsDir()));
  return model;
}

// The SRDF's `ready` state.
inline Eigen::VectorXd pandaReady() {
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

}  // namespace pats::motion::test
