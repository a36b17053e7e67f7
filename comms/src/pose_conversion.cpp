#include "pats/comms/pose_conversion.hpp"

#include <cmath>

#include "pats/comms/dds_error.hpp"

namespace pats::comms {

namespace {
// Below this norm a quaternion carries no usable orientation.
constexpr double kMinQuaternionNorm = 1e-9;
}

msg::Point toPointMsg(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d toEigen(const msg::Point& p) { return {p.x_, p.y_, p.z_}; }
msg::Vector3 toVector3Msg(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d toEigen(const msg::Vector3& v) { return {v.x_, v.y_, v.z_}; }

msg::Quaternion toQuaternionMsg(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}

Eigen::Quaterniond toEigen(const msg::Quaternion& q) {
  Eigen::Quaterniond e(q.w_, q.x_, q.y_, q.z_);
  if (!e.coeffs().allFinite()) throw MessageError("quaternion has non-finite components");
  const double norm = e.norm();
  if (norm < kMinQuaternionNorm) throw MessageError("quaternion has zero norm");
  e.coeffs() /= norm;
  return e;
}

msg::Pose toPoseMsg(const Eigen::Isometry3d& pose) {
  msg::Pose out{};
  out.position_ = toPointMsg(pose.translation());
  out.orientation_ = toQuaternionMsg(Eigen::Quaterniond(pose.rotation()).normalized());
  return out;
}

Eigen::Isometry3d toIsometry(const msg::Pose& pose) {
  const Eigen::Vector3d t = toEigen(pose.position_);
  if (!t.allFinite()) throw MessageError("pose position has non-finite components");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = toEigen(pose.orientation_).toRotationMatrix();
  out.translation() = t;
  return out;
}

msg::Transform toTransformMsg(const Eigen::Isometry3d& transform) {
  msg::Transform out{};
  out.translation_ = toVector3Msg(transform.translation());
  out.rotation_ = toQuaternionMsg(Eigen::Quaterniond(transform.rotation()).normalized());
  return out;
}

Eigen::Isometry3d toIsometry(const msg::Transform& transform) {
  const Eigen::Vector3d t = toEigen(transform.translation_);
  if (!t.allFinite()) throw MessageError("transform translation has non-finite components");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = toEigen(transform.rotation_).toRotationMatrix();
  out.translation() = t;
  return out;
}

}  // namespace pats::comms
