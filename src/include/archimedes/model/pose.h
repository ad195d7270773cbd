// Rigid poses (4x4 homogeneous matrices, row-major in files, column vectors in code).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace archimedes {

using Pose = Eigen::Matrix4d;

// Why `pose` is not a rigid motion (rotation + translation, no scale, shear, mirror or
// projective row), or nullopt if it is. `tolerance` bounds |R^T R - I| and |det R - 1|.
std::optional<std::string> WhyNotRigid(const Pose& pose, double tolerance = 1e-6);

// Rotation from extrinsic X-Y-Z Euler angles in radians (scipy from_euler('xyz')).
Eigen::Matrix3d RotationFromExtrinsicXyz(double rx, double ry, double rz);

Pose MakePose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

}  // namespace archimedes
