#pragma once
/// \file
/// \brief Eigen ↔ geometry_msgs Point / Vector3 / Quaternion / Pose.
///
/// A Pose is the transform from its frame (header.frame_id of the enclosing message) to the
/// body: position in metres, orientation a unit quaternion (x, y, z, w).

#include <Eigen/Geometry>

#include "pats/comms/messages.hpp"

namespace pats::comms {

msg::Point toPointMsg(const Eigen::Vector3d& p);
Eigen::Vector3d toEigen(const msg::Point& p);
msg::Vector3 toVector3Msg(const Eigen::Vector3d& v);
Eigen::Vector3d toEigen(const msg::Vector3& v);
msg::Quaternion toQuaternionMsg(const Eigen::Quaterniond& q);
/// \brief The normalised quaternion. \throws MessageError if non-finite or of norm ~0.
Eigen::Quaterniond toEigen(const msg::Quaternion& q);

/// \brief Pose of a rigid transform (its rotation part must be a rotation).
msg::Pose toPoseMsg(const Eigen::Isometry3d& pose);
/// \brief Rigid transform of a pose (orientation normalised).
/// \throws MessageError if the position is non-finite or the quaternion invalid.
Eigen::Isometry3d toIsometry(const msg::Pose& pose);

/// \brief geometry_msgs/Transform of a rigid transform (tf convention: maps points of the child
/// frame into the parent frame).
msg::Transform toTransformMsg(const Eigen::Isometry3d& transform);
/// \brief Rigid transform of a Transform. \throws MessageError as toIsometry(Pose).
Eigen::Isometry3d toIsometry(const msg::Transform& transform);

}  // namespace pats::comms
