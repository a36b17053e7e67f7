#include "pats/motion/arm_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "pats/motion/inverse_kinematics.hpp"
#include "pats/motion/outcome.hpp"
#include "robot_fixture.hpp"

namespace pats::motion {
namespace {

TEST(ArmModel, PandaHasTheOfficialLimits) {
  PATS_REQUIRE_ROBOTS();
  const auto model = test::panda();
  ASSERT_EQ(model->dof(), 7);
  const auto& l = model->limits();
  EXPECT_EQ(l[0].name, "panda_joint1");
  EXPECT_DOUBLE_EQ(l[0].upper, 2.8973);   // not the URDF's 2.9671
  EXPECT_DOUBLE_EQ(l[3].lower, -3.0718);
  EXPECT_DOUBLE_EQ(l[3].upper, -0.0698);  // official, not the URDF's 0.0873 nor the soft 0.0175
  EXPECT_DOUBLE_EQ(l[5].lower, -0.0175);
  EXPECT_DOUBLE_EQ(l[5].upper, 3.7525);
  EXPECT_DOUBLE_EQ(l[0].maxVelocity, 2.175);
  EXPECT_DOUBLE_EQ(l[6].maxVelocity, 2.61);
  EXPECT_DOUBLE_EQ(l[1].maxAcceleration, 1.875);
  EXPECT_DOUBLE_EQ(l[6].maxAcceleration, 5.0);
  // link0..link7, hand, two fingers carry collision meshes.
  EXPECT_EQ(model->collisionLinks().size(), 11u);
  EXPECT_GE(model->disabledPairs().size(), 30u);
  // The SRDF's named arm states (the hand's "open"/"close" do not set the arm's joints).
  ASSERT_EQ(model->namedStates().count("ready"), 1u);
  EXPECT_TRUE(model->namedStates().at("ready").isApprox(test::pandaReady()));
  EXPECT_EQ(model->namedStates().count("open"), 0u);
  EXPECT_EQ(model->namedStates().size(), 3u);  // ready, extended, transport
}

TEST(ArmModel, PandaForwardKinematicsAtReady) {
  PATS_REQUIRE_ROBOTS();
  const Eigen::Isometry3d tcp = test::panda()->forwardKinematics(test::pandaReady());
  // At `ready` the flange is ≈ (0.307, 0, 0.590) with the hand pointing down; TCP 0.1034 m lower.
  EXPECT_NEAR(tcp.translation().x(), 0.307, 0.005);
  EXPECT_NEAR(tcp.translation().y(), 0.0, 1e-3);
  EXPECT_NEAR(tcp.translation().z(), 0.590 - kPandaTcpOffset, 0.005);
  EXPECT_GT(tcp.linear().col(2).dot(-Eigen::Vector3d::UnitZ()), 0.9999);
}

TEST(ArmModel, IiwaLoadsFromTheSameCode) {
  PATS_REQUIRE_ROBOTS();
  const auto model = test::iiwa();
  ASSERT_EQ(model->dof(), 7);
  EXPECT_EQ(model->limits()[0].name, "joint_a1");
  EXPECT_DOUBLE_EQ(model->limits()[1].upper, 2.0942);
  EXPECT_DOUBLE_EQ(model->limits()[3].maxVelocity, 1.3089);
  EXPECT_EQ(model->collisionLinks().size(), 8u);
  // Stretched upright: 0.36 + 0.42 + 0.4 + 0.126 m above the base.
  const Eigen::Isometry3d tool = model->forwardKinematics(Eigen::VectorXd::Zero(7));
  EXPECT_NEAR(tool.translation().z(), 1.306, 1e-6);
  EXPECT_NEAR(tool.translation().x(), 0.0, 1e-6);
}

TEST(ArmModel, MissingFilesAreTypedErrors) {
  ArmModelConfig config;
  config.urdfPath = "/nonexistent.urdf";
  EXPECT_THROW(ArmModel::load(config), MotionError);
  PATS_REQUIRE_ROBOTS();
  config = pandaConfig(test::robotsDir());
  config.tipLink = "no_such_link";
  EXPECT_THROW(ArmModel::load(config), MotionError);
}

void roundTrip(const std::shared_ptr<const ArmModel>& model, const char* name) {
  InverseKinematics ik(model, IkParams{});
  std::mt19937 rng(11);
  constexpr int kSamples = 40;
  int solved = 0;
  for (int s = 0; s < kSamples; ++s) {
    Eigen::VectorXd q(model->dof());
    for (int i = 0; i < model->dof(); ++i) {
      const auto& l = model->limits()[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
    }
    const Eigen::Isometry3d target = model->forwardKinematics(q);
    const auto result = ik.solve(target, model->midConfiguration());
    if (!result) continue;
    ++solved;
    ASSERT_TRUE(model->withinLimits(result.value()));
    const Eigen::Isometry3d reached = model->forwardKinematics(result.value());
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-4);
    EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle(), 1e-3);
  }
  std::printf("%s IK round trip: %d/%d solved\n", name, solved, kSamples);
  EXPECT_GE(solved, kSamples * 9 / 10);
}

TEST(InverseKinematics, RoundTripPanda) {
  PATS_REQUIRE_ROBOTS();
  roundTrip(test::panda(), "Panda");
}

TEST(InverseKinematics, RoundTripIiwa) {
  PATS_REQUIRE_ROBOTS();
  roundTrip(test::iiwa(), "iiwa");
}

TEST(InverseKinematics, FarTargetIsUnreachable) {
  PATS_REQUIRE_ROBOTS();
  InverseKinematics ik(test::panda(), IkParams{});
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 2.0, 0.0, 0.5;
  const auto result = ik.solve(far, test::pandaReady());
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.rejection().code, RejectionCode::Unreachable);
  EXPECT_NE(result.rejection().reason.find("unreachable"), std::string::npos);
}

// Refused solutions do not end the search: the restarts go on until accepted ones are found
// (the planners pass "collision-free" here).
TEST(InverseKinematics, SolveAllSkipsRefusedSolutionsAndKeepsSearching) {
  PATS_REQUIRE_ROBOTS();
  const auto model = test::panda();
  InverseKinematics ik(model, IkParams{});
  const Eigen::Isometry3d target = model->forwardKinematics(test::pandaReady());
  // Unfiltered, the first solution is the seed's own (joint 3 at 0).
  const auto plain = ik.solveAll(target, test::pandaReady(), 1);
  ASSERT_EQ(plain.size(), 1U);
  EXPECT_LT(std::abs(plain[0][2]), 0.1);
  int refused = 0;
  const auto swung = [&](const Eigen::VectorXd& q) {
    if (q[2] > 0.4) return true;
    ++refused;
    return false;
  };
  const auto accepted = ik.solveAll(target, test::pandaReady(), 2, swung);
  EXPECT_GE(refused, 1);
  ASSERT_FALSE(accepted.empty());
  for (const auto& q : accepted) {
    EXPECT_GT(q[2], 0.4);
    EXPECT_TRUE(model->withinLimits(q));
    EXPECT_LT((model->forwardKinematics(q).translation() - target.translation()).norm(), 1e-4);
  }
  // Nothing acceptable: empty, not the refused ones.
  EXPECT_TRUE(ik.solveAll(target, test::pandaReady(), 2, [](const Eigen::VectorXd&) { return false; }).empty());
}

}  // namespace
}  // namespace pats::motion
