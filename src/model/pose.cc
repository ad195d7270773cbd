#include "archimedes/model/pose.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>

namespace archimedes {

std::optional<std::string> WhyNotRigid(const Pose& pose, double tolerance) {
  if (!pose.allFinite()) return "it has a NaN or infinite entry";
  const Eigen::RowVector4d last_row = pose.row(3);
  if ((last_row - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > tolerance) {
    return fmt::format("its last row is ({:g} {:g} {:g} {:g}), not (0 0 0 1)", last_row[0],
                       last_row[1], last_row[2], last_row[3]);
  }
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = r.determinant();
  if (det < 0) return fmt::format("its rotation part is a mirror (determinant {:g})", det);
  if (orthogonality > tolerance || std::abs(det - 1.0) > tolerance) {
    return fmt::format(
        "its rotation part is not orthonormal (|R^T R - I| = {:.3g}, det = {:.6g}): scale or "
        "shear",
        orthogonality, det);
  }
  return std::nullopt;
}

Eigen::Matrix3d RotationFromExtrinsicXyz(double rx, double ry, double rz) {
  // Extrinsic x, then y, then z about the fixed axes: R = Rz * Ry * Rx.
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Pose MakePose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Pose pose = Pose::Identity();
  pose.topLeftCorner<3, 3>() = rotation;
  pose.topRightCorner<3, 1>() = translation;
  return pose;
}

}  // namespace archimedes
