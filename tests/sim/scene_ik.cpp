#include "scene_ik.hpp"

#include <array>
#include <stdexcept>

namespace pats::sim::test {
namespace {

constexpr int kArmJoints = 7;
constexpr int kMaxIterations = 500;
constexpr double kDamping = 0.05;
constexpr double kPositionTolerance = 1e-4;  // m
constexpr double kAngleTolerance = 1e-3;     // rad
constexpr double kMaxStep = 0.2;             // rad per iteration

bool isRobotBody(const mjModel* m, int body) {
  const char* name = mj_id2name(m, mjOBJ_BODY, body);
  return name != nullptr && std::string(name).rfind("panda_", 0) == 0;
}

}  // namespace

SceneIk::SceneIk(const std::filesystem::path& scene_file) {
  std::array<char, 1000> error{};
  model_ = mj_loadXML(scene_file.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  if (model_ == nullptr) throw std::runtime_error(error.data());
  data_ = mj_makeData(model_);
  site_ = mj_name2id(model_, mjOBJ_SITE, "tcp");
}

SceneIk::~SceneIk() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void SceneIk::setArm(const std::vector<double>& q) const {
  for (int j = 0; j < kArmJoints; ++j) data_->qpos[j] = q[static_cast<std::size_t>(j)];
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
}

Eigen::Isometry3d SceneIk::tcp(const std::vector<double>& q) const {
  setArm(q);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site_);
  pose.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat + 9 * site_);
  return pose;
}

std::optional<std::vector<double>> SceneIk::solve(const Eigen::Isometry3d& target,
                                                  const std::vector<double>& seed) const {
  std::vector<double> q = seed;
  std::vector<mjtNum> jacp(static_cast<std::size_t>(3 * model_->nv));
  std::vector<mjtNum> jacr(static_cast<std::size_t>(3 * model_->nv));
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::Isometry3d now = tcp(q);
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = target.translation() - now.translation();
    const Eigen::AngleAxisd rotation(target.linear() * now.linear().transpose());
    error.tail<3>() = rotation.angle() * rotation.axis();
    if (error.head<3>().norm() < kPositionTolerance && error.tail<3>().norm() < kAngleTolerance) return q;
    mj_jacSite(model_, data_, jacp.data(), jacr.data(), site_);
    Eigen::Matrix<double, 6, kArmJoints> jacobian;
    for (int c = 0; c < kArmJoints; ++c) {
      for (int r = 0; r < 3; ++r) {
        jacobian(r, c) = jacp[static_cast<std::size_t>(r * model_->nv + c)];
        jacobian(r + 3, c) = jacr[static_cast<std::size_t>(r * model_->nv + c)];
      }
    }
    const Eigen::Matrix<double, 6, 6> jjt =
        jacobian * jacobian.transpose() + kDamping * kDamping * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, kArmJoints, 1> dq = jacobian.transpose() * jjt.ldlt().solve(error);
    if (dq.cwiseAbs().maxCoeff() > kMaxStep) dq *= kMaxStep / dq.cwiseAbs().maxCoeff();
    for (int j = 0; j < kArmJoints; ++j) {
      const double lower = model_->jnt_range[2 * j];
      const double upper = model_->jnt_range[2 * j + 1];
      q[static_cast<std::size_t>(j)] = std::clamp(q[static_cast<std::size_t>(j)] + dq[j], lower, upper);
    }
  }
  return std::nullopt;
}

std::vector<std::string> SceneIk::robotContacts(const std::vector<double>& q, bool ignore_objects) const {
  mj_resetData(model_, data_);
  for (int j = 0; j < kArmJoints; ++j) data_->qpos[j] = q[static_cast<std::size_t>(j)];
  mj_forward(model_, data_);
  std::vector<std::string> touched;
  for (int c = 0; c < data_->ncon; ++c) {
    const int b1 = model_->geom_bodyid[data_->contact[c].geom1];
    const int b2 = model_->geom_bodyid[data_->contact[c].geom2];
    if (isRobotBody(model_, b1) == isRobotBody(model_, b2)) continue;
    const int other = isRobotBody(model_, b1) ? b2 : b1;
    const bool is_object = model_->body_jntadr[other] >= 0;
    if (ignore_objects && is_object) continue;
    const char* name = mj_id2name(model_, mjOBJ_BODY, other);
    touched.emplace_back(name != nullptr ? name : "world");
  }
  return touched;
}

Eigen::Isometry3d SceneIk::topDown(const Eigen::Vector3d& position) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << 1, 0, 0,  //
      0, -1, 0,              //
      0, 0, -1;
  pose.translation() = position;
  return pose;
}

Eigen::Isometry3d SceneIk::frontal(const Eigen::Vector3d& position, double yaw, double pitch) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d forward;
  forward << 0, 0, 1,  //
      0, 1, 0,         //
      -1, 0, 0;
  // Pitch turns the approach (hand z) down about the base y axis before the yaw.
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() * forward;
  pose.translation() = position;
  return pose;
}

std::optional<std::vector<double>> SceneIk::solveFromSeeds(const Eigen::Isometry3d& target,
                                                           const std::vector<std::vector<double>>& seeds) const {
  for (const auto& seed : seeds) {
    if (auto q = solve(target, seed)) return q;
  }
  return std::nullopt;
}

}  // namespace pats::sim::test
